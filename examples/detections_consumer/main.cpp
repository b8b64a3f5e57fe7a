// detections_consumer: prints each RGBD_DETECTIONS message, with its best detection.
//   detections_consumer [LCM_URL [CHANNEL]]     e.g. 'file:///tmp/run.lcmlog?speed=0'
#include <lcm/lcm-cpp.hpp>
#include <rgbd/detection_list_t.hpp>

#include <cstdio>
#include <string>

struct Printer {
  void onDetections(const lcm::ReceiveBuffer*, const std::string&, const rgbd::detection_list_t* msg) {
    std::printf("frame %lld: %d detections", static_cast<long long>(msg->seq), msg->num_detections);
    if (msg->best >= 0 && msg->best < msg->num_detections) {
      const rgbd::detection_t& d = msg->detections[msg->best];
      std::printf(", best: segment %d score %.3f box %d,%d %dx%d centroid %.2f %.2f %.2f m", d.segment_id, d.score,
                  d.box_x, d.box_y, d.box_width, d.box_height, d.centroid[0], d.centroid[1], d.centroid[2]);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
};

int main(int argc, char** argv) {
  const std::string url = argc > 1 ? argv[1] : "", channel = argc > 2 ? argv[2] : "RGBD_DETECTIONS";
  if (url == "-h" || url == "--help") {
    std::printf("usage: detections_consumer [LCM_URL [CHANNEL]] (default: $LCM_DEFAULT_URL, RGBD_DETECTIONS)\n");
    return 0;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "detections_consumer: cannot open LCM URL '%s'\n", url.c_str());
    return 1;
  }
  Printer printer;
  lcm.subscribe(channel, &Printer::onDetections, &printer);
  while (lcm.handle() == 0) {  // a file:// log ends with -1
  }
  return 0;
}
