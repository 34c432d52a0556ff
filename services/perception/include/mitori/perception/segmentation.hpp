// Which pixels of a depth frame are the assembly parts, and which part (thesis 3.1, 3.2):
//  - background subtraction against the empty scene (the table without the parts), learnt as
//    the per-pixel median of a few frames so that sensor noise does not become foreground;
//  - of the foreground, the environment object is what stays: each pixel keeps the depth it
//    has shown most often (the mode of its depth histogram through the sequence, estimated by
//    a majority vote in constant memory per pixel), and a pixel at that depth is the
//    environment object, a pixel nearer than it the grasped object (which moves, so it never
//    holds a pixel long enough to become its mode). A nearer depth does not wear the mode down:
//    the grasped part and the hand pass over the block again and again, hover over the hole
//    and go down into it, and a vote they could wear down turns the block under them into the
//    part (the peg then vanishes from the grasped pixels as it enters the hole). It replaces
//    the mode only when it has held the pixel, at one depth, for as many frames in a row as
//    the mode has votes;
//  - the first warm_up_frames frames are the warm-up: the scene must show the environment object
//    alone (the demonstrator's hand still out of view), and every part pixel counts as
//    environment while the modes form. After that, a grasped object that stays still for
//    as long as the environment was seen there (at most max_votes frames) becomes environment
//    too, as an assembled part should;
//  - small specks in either mask (noise, edge pixels) are removed by an opening and a minimum
//    blob size.
// Frames are row-major millimetres, 0 = no return. OpenCV is used inside, not in this header.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mitori::perception {

struct SegmentationConfig {
  uint16_t foreground_threshold_mm = 10;  // nearer than the empty scene by this: a part
  uint16_t stable_tolerance_mm = 6;       // within this of the pixel's mode: the same surface
  uint16_t nearer_margin_mm = 6;          // nearer than the mode by this: the grasped object
  int warm_up_frames = 30;                // the environment alone, at the start (2 s at 15 fps)
  int min_votes = 10;                     // agreeing frames before a pixel's mode is trusted
  int max_votes = 300;                    // cap: a pixel forgets a surface that left in ~this many frames
  int min_blob_pixels = 25;               // connected regions smaller than this are dropped
  std::string problem() const;            // empty when usable
};

// Every n-th pixel in u and v becomes a point: about 140 columns whatever the resolution, so a
// 640x480 frame costs the matcher what a 280x200 one does (more points add little accuracy
// once the faces are covered, and the matcher's time grows with them).
inline int point_stride_for(int width) { return width <= 210 ? 1 : (width + 70) / 140; }
// The grasped part is small in the image and mostly hidden by the fingers: what is left of it
// is sampled twice as densely (about 280 columns), or its pose rests on too few points.
inline int grasped_point_stride_for(int width) { return std::max(1, point_stride_for(width) / 2); }

enum class PixelClass : uint8_t { kBackground = 0, kEnvironment = 1, kGrasped = 2, kInvalid = 3 };

struct SegmentationCounts {
  int environment = 0;
  int grasped = 0;
  int invalid = 0;
};

class Segmenter {
 public:
  // Throws std::invalid_argument for a bad size or config.
  Segmenter(int width, int height, SegmentationConfig config = {});

  // The empty scene: add a few frames, then finish (per-pixel median of the valid values).
  void add_background_frame(std::span<const uint16_t> depth_mm);
  void finish_background();
  bool has_background() const { return !background_.empty(); }
  // The learnt background, to keep across restarts (the empty table is not seen again), and
  // putting it back; false when the size does not match this segmenter's.
  const std::vector<uint16_t>& background() const { return background_; }
  bool set_background(std::vector<uint16_t> background);

  // Classifies one frame into `out` (width x height) and updates each pixel's history.
  SegmentationCounts classify(std::span<const uint16_t> depth_mm, std::span<PixelClass> out);

  // Past the warm-up: the grasped object can be told from the environment.
  bool ready() const { return frames_ >= static_cast<uint64_t>(config_.warm_up_frames); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void check_size(size_t n, const char* what) const;

  int width_;
  int height_;
  SegmentationConfig config_;
  std::vector<std::vector<uint16_t>> background_frames_;
  std::vector<uint16_t> background_;
  std::vector<uint16_t> mode_depth_;  // per pixel: the depth voted for
  std::vector<int16_t> mode_votes_;
  // Per pixel: a nearer surface seen there frame after frame, and for how many frames.
  std::vector<uint16_t> nearer_depth_;
  std::vector<int16_t> nearer_run_;
  std::vector<uint8_t> environment_mask_, grasped_mask_;  // this frame's, kept to reuse
  uint64_t frames_ = 0;
};

}  // namespace mitori::perception
