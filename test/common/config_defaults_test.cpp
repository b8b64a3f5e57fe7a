// One source of every default: each program's options without a config file
// (`PROG --config EMPTY --print-config`, i.e. the params structs' defaults) equal
// what config/<module>.yaml says, key by key. A program that is not built is skipped.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

using Flat = std::map<std::string, std::vector<std::string>>;

// As the config loader reads YAML: nested maps are dash-joined names, '-' and '_' alike.
void flatten(const YAML::Node& node, const std::string& prefix, Flat& out) {
  for (const auto& kv : node) {
    std::string key = prefix + kv.first.as<std::string>();
    for (char& c : key)
      if (c == '-') c = '_';
    if (kv.second.IsMap()) {
      flatten(kv.second, key + "_", out);
    } else if (kv.second.IsSequence()) {
      for (const auto& item : kv.second) out[key].push_back(item.as<std::string>());
    } else {
      out[key] = {kv.second.IsNull() ? std::string() : kv.second.as<std::string>()};
    }
  }
}

// What --print-config writes (YamlConfig::to_config): one `key: value` a line, a
// list as [a,b] (a vector's default string in brackets: [[a,b]]).
Flat parsePrinted(const std::string& text) {
  Flat out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 2);
    std::vector<std::string>& values = out[line.substr(0, colon)];
    if (value.size() < 2 || value.front() != '[' || value.back() != ']') {
      values = {value};
      continue;
    }
    while (value.size() >= 2 && value.front() == '[' && value.back() == ']') value = value.substr(1, value.size() - 2);
    std::istringstream items(value);
    for (std::string item; std::getline(items, item, ',');) {
      item.erase(0, item.find_first_not_of(' '));
      values.push_back(item);
    }
  }
  return out;
}

// The same value written two ways: 8 and 8.0, true and 1.
std::string normalised(const std::string& v) {
  if (v == "true" || v == "on" || v == "yes") return "1";
  if (v == "false" || v == "off" || v == "no") return "0";
  try {
    size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.12g", d);
      return buf;
    }
  } catch (const std::exception&) {
  }
  return v;
}

std::vector<std::string> normalised(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const std::string& v : values) out.push_back(normalised(v));
  return out;
}

struct Case {
  std::string program, module;
  std::set<std::string> not_checked;  // see the note at INSTANTIATE below
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.program; }

class ConfigDefaults : public ::testing::TestWithParam<Case> {};

TEST_P(ConfigDefaults, ProgramDefaultsAreTheYaml) {
  const Case& c = GetParam();
  const std::string bin = rgbd::test::binDir() + "/" + c.program;
  if (!std::filesystem::exists(bin)) GTEST_SKIP() << c.program << " is not built";
  rgbd::test::TempDir dir;
  const std::string empty = dir.str() + "/empty.yaml";
  std::ofstream(empty) << "{}\n";
  const rgbd::test::CommandResult r = rgbd::test::runShell(bin + " --config " + empty + " --print-config 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Flat defaults, yaml;
  defaults = parsePrinted(r.output);
  flatten(YAML::LoadFile(rgbd::test::sourceDir() + "/config/" + c.module + ".yaml"), "", yaml);
  ASSERT_FALSE(yaml.empty());
  for (const auto& [key, values] : yaml) {
    if (c.not_checked.count(key)) {
      std::cout << c.program << ": '" << key << "' not checked (see the test's note)\n";
      continue;
    }
    ASSERT_TRUE(defaults.count(key)) << c.program << " prints no default for '" << key << "'\n" << r.output;
    EXPECT_EQ(normalised(defaults.at(key)), normalised(values))
        << c.program << ": the default of '" << key << "' differs from config/" << c.module << ".yaml";
  }
}

// Not checked, and why:
// - flags print no default (hog-detector size_prior, rgbd-viewer display); their YAML
//   values are the code's defaults (read by hand). rgbd-synth captures no option's default,
//   so it has no case here; its four keys equal main.cpp's values (read by hand).
INSTANTIATE_TEST_SUITE_P(Programs, ConfigDefaults,
                         ::testing::Values(Case{"kinect-capture", "kinect-capture", {}},
                                           Case{"cloud-filter", "cloud-filter", {}},
                                           Case{"segmenter", "segmenter", {}},
                                           Case{"hog-detector", "hog-detector", {"size_prior"}},
                                           Case{"dnn-detector", "dnn-detector", {}},
                                           Case{"rgbd-viewer", "viewer", {"display"}}),
                         [](const auto& info) {
                           std::string name = info.param.program;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
