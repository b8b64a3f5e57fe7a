#include <gtest/gtest.h>

#include "rgbd/segmenter/disjoint_sets.hpp"

using rgbd::DisjointSets;

TEST(DisjointSets, StartsAsSingletons) {
  DisjointSets s(5);
  EXPECT_EQ(s.sets(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.find(i), i);
    EXPECT_EQ(s.setSize(i), 1);
  }
}

TEST(DisjointSets, UniteJoinsTransitivelyAndCountsSizes) {
  DisjointSets s(6);
  EXPECT_TRUE(s.unite(0, 1));
  EXPECT_TRUE(s.unite(2, 3));
  EXPECT_TRUE(s.unite(1, 3));
  EXPECT_FALSE(s.unite(0, 2));  // already one set
  EXPECT_EQ(s.find(0), s.find(3));
  EXPECT_NE(s.find(0), s.find(4));
  EXPECT_EQ(s.setSize(2), 4);
  EXPECT_EQ(s.setSize(5), 1);
  EXPECT_EQ(s.sets(), 3u);
}

TEST(DisjointSets, LongChainStaysCorrect) {
  const int n = 100000;
  DisjointSets s(n);
  for (int i = 1; i < n; ++i) s.unite(i - 1, i);
  EXPECT_EQ(s.sets(), 1u);
  EXPECT_EQ(s.setSize(n - 1), n);
  EXPECT_EQ(s.find(0), s.find(n - 1));
}

TEST(DisjointSets, ResetAndEmpty) {
  DisjointSets s;
  EXPECT_EQ(s.sets(), 0u);
  s.reset(3);
  s.unite(0, 2);
  s.reset(3);
  EXPECT_EQ(s.sets(), 3u);
  EXPECT_NE(s.find(0), s.find(2));
}
