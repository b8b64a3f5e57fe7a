// rgbd-composite: real backpacks pasted into real RGB-D frames, as TUM sequence folders with
// the visible box of each backpack in labels.csv, one folder per background of a split.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "contact_sheet.hpp"
#include "rgbd/composite/sequence.hpp"
#include "rgbd/composite/split.hpp"
#include "rgbd/config.hpp"

namespace fs = std::filesystem;
using namespace rgbd::composite;

namespace {

struct Run {
  bool unseen = false;
  std::string out;
  int frames = 6, negatives = 1;
  uint64_t seed = 1;
  CompositeOptions options;
  ContactSheet* sheet = nullptr;  ///< gets the first composite of every sheet_stride-th sequence
  int sheet_stride = 1;
};

struct Totals {
  int sequences = 0, positives = 0, negatives = 0, refused = 0;
  double cpu_s = 0;
};

/// Writes one background's sequence; returns false (with a line on stderr) when it cannot be read.
bool writeSequence(const Background& b, const std::vector<BackpackCutout>& cutouts, const Run& run, Totals& tot) {
  std::vector<rgbd::RgbdFrame> frames;
  try {
    frames = readBackgroundFrames(b);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-composite: " << e.what() << "\n";
    return false;
  }
  SequenceOptions so;
  so.composites = run.frames;
  so.negatives = b.all_negatives ? std::max(run.negatives, static_cast<int>(frames.size())) : run.negatives;
  so.seed = run.seed;
  so.composite = run.options;
  const SequenceResult r = writeCompositeSequence(run.out, b.name, frames, cutouts, so);
  for (const std::string& why : r.refusals) std::cerr << "rgbd-composite: " << b.name << " " << why << "\n";
  if (run.sheet && r.first && tot.sequences % run.sheet_stride == 0) {
    const Placement& p = r.first->placement;
    std::ostringstream cap;
    cap << b.name << "  " << p.instance.substr(0, 22) << "  " << (p.pose.lying ? "lying" : "standing") << " "
        << std::setprecision(2) << p.distance_m << " m, vis " << p.visible_fraction;
    run.sheet->add(r.first->frame, p.box, cap.str());
  }
  std::cout << b.name << ": " << r.positives << " with a backpack, " << r.negatives << " without";
  if (!r.no_plane.empty()) std::cout << " (no backpack: " << r.no_plane << ")";
  else std::cout << ", plane tilt " << std::lround(r.tilt_deg) << " deg";
  if (r.positives) std::cout << ", " << std::setprecision(3) << 1000.0 * r.cpu_s / r.positives << " ms CPU a composite";
  std::cout << std::endl;  // flushed: a later error line on stderr must not join it
  ++tot.sequences;
  tot.positives += r.positives;
  tot.negatives += r.negatives;
  tot.refused += static_cast<int>(r.refusals.size());
  tot.cpu_s += r.cpu_s;
  return true;
}

void listSplit(const SplitConfig& c, const std::vector<BackpackCutout>& cutouts, bool unseen) {
  std::cout << (unseen ? "unseen" : "train") << " split, data " << c.data_dir << "\ninstances:";
  for (const auto& cut : cutouts) std::cout << " " << cut.name;
  std::cout << "\nbackgrounds:\n";
  for (const auto& b : c.backgrounds(unseen)) std::cout << "  " << b.name << "  " << b.uri << "\n";
  std::cout << "backpacks-32px: n % " << c.tiny_unseen_modulus << (unseen ? " == 0" : " != 0") << "\n";
}

// The cut-outs of the --instances kinds, in the order given; throws on an unknown kind.
std::vector<BackpackCutout> loadInstances(const SplitConfig& cfg, const std::string& kinds, bool unseen) {
  std::vector<BackpackCutout> out;
  std::stringstream ss(kinds);
  for (std::string kind; std::getline(ss, kind, ',');) {
    std::vector<BackpackCutout> more;
    if (kind == "coco") {
      more = loadCutouts(cfg.instances_csv, cfg.unseen_photos, unseen, cfg.excluded_photos);
    } else if (kind == "tiny") {
      more = loadTinyCutouts(cfg.tiny_boxes_csv, cfg.tiny_unseen_modulus, unseen, cfg.tiny_min_side);
    } else if (kind == "prototype") {
      if (!unseen) throw std::runtime_error("--instances prototype: the prototypes are on the unseen side only");
      for (const std::string& p : cfg.unseen_prototypes) more.push_back(photoCutout(p));
    } else {
      throw std::runtime_error("--instances: unknown kind '" + kind + "' (coco, tiny, prototype)");
    }
    out.insert(out.end(), more.begin(), more.end());
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-composite: real backpacks (photos with instance masks) pasted into real RGB-D frames, standing\n"
               "or lying on the fitted support plane, z-tested, with Kinect-like depth; one TUM sequence folder\n"
               "per background of the split (labels.csv: the visible box; composites.csv: what was drawn)."};
  Run run;
  std::string split = "train", config = rgbd::configDir() + "/composite.yaml", data_dir;
  bool list = false;
  std::string sheet_path, instances = "coco";
  int sheet_tiles = 12;
  app.add_option("--split", split, "train or unseen (config/composite.yaml says which is which)")
      ->check(CLI::IsMember({"train", "unseen"}));
  app.add_option("--config", config, "the split's yaml")->capture_default_str();
  app.add_option("--data-dir", data_dir, "the shared real data (default: the yaml's data_dir, from the project root)");
  app.add_option("--out", run.out, "parent folder of the sequence folders");
  app.add_option("--frames-per-background", run.frames, "composites per background")->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--negatives-per-background", run.negatives, "bare real frames (no backpack) per background")
      ->check(CLI::Range(0, 10000))->capture_default_str();
  app.add_option("--seed", run.seed, "random seed: the same seed and options give the same bytes")->capture_default_str();
  app.add_option("--sheet", sheet_path, "also write a contact sheet PNG (colour + depth of composites) here");
  app.add_option("--sheet-tiles", sheet_tiles, "about this many tiles: the first composite of every n-th sequence")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--max-upscale", run.options.max_upscale,
                 "refuse placements that enlarge the cut-out more than this (0 = no limit; e.g. 2.5 for the 32-px "
                 "photos, which then stand far away)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--instances", instances,
                 "which backpacks, a comma list: coco (backpacks/, with masks), tiny (backpacks-32px/ of the split, "
                 "cut out by GrabCut), prototype (the unseen side's novel.unseen_prototypes, GrabCut)")
      ->capture_default_str();
  app.add_flag("--list", list, "print the split's instances and backgrounds, then exit");
  if (const int rc = rgbd::parseCommandLine(app, argc, argv); rc >= 0) return rc;
  run.unseen = split == "unseen";

  SplitConfig cfg;
  std::vector<BackpackCutout> cutouts;
  try {
    cfg = loadSplitConfig(config, data_dir);
    if (!fs::is_directory(cfg.data_dir)) throw std::runtime_error("data dir " + cfg.data_dir + " does not exist");
    cutouts = loadInstances(cfg, instances, run.unseen);
    if (cutouts.empty()) throw std::runtime_error("no " + instances + " instance in the " + split + " split");
  } catch (const std::exception& e) {
    std::cerr << "rgbd-composite: " << e.what() << "\n";
    return 1;
  }
  if (list) {
    listSplit(cfg, cutouts, run.unseen);
    return 0;
  }
  if (run.out.empty()) {
    std::cerr << "rgbd-composite: --out is required (the parent folder of the sequences)\n";
    return 1;
  }
  Totals tot;
  ContactSheet sheet;
  if (!sheet_path.empty()) {
    run.sheet = &sheet;
    const int n = static_cast<int>(cfg.backgrounds(run.unseen).size());
    run.sheet_stride = std::max(1, (n + sheet_tiles - 1) / sheet_tiles);
  }
  try {
    for (const auto& b : cfg.backgrounds(run.unseen))
      if (!writeSequence(b, cutouts, run, tot)) return 1;
    if (run.sheet) sheet.write(sheet_path);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-composite: " << e.what() << "\n";
    return 1;
  }
  std::cout << "total (" << split << "): " << tot.sequences << " sequences, " << tot.positives
            << " frames with a backpack, " << tot.negatives << " without, " << tot.refused << " refused";
  if (tot.positives) std::cout << ", " << std::setprecision(3) << 1000.0 * tot.cpu_s / tot.positives << " ms CPU a composite";
  std::cout << "\n";
  return 0;
}
