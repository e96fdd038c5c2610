// Renders the striped target scene of rendered_scene.h, pixel by pixel.
#include "tests/unit/tracker/rendered_scene.h"

#include "rt/seeded_random.h"

namespace rgbt::test {

FrameSet render_scene(const Box& target, std::uint64_t noise_seed, cv::Size size) {
  FrameSet f = render_background(noise_seed, size);
  draw_target(f, target);
  return f;
}

FrameSet render_background(std::uint64_t noise_seed, cv::Size size) {
  rt::SeededRandom random(noise_seed);
  FrameSet f;
  f.visible.create(size, CV_8UC3);
  f.infrared.create(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const int ground = 90 + ((x / 16 + y / 16) % 2) * 30;
      // 8 times a draw on a 2^-53 grid is exact in double arithmetic: every ISA gets these bytes.
      const auto noise = static_cast<int>(8.0 * random.uniform());
      f.visible.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>(ground + noise), static_cast<std::uint8_t>(ground),
                    static_cast<std::uint8_t>(ground - noise));
      f.infrared.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(60 + (x / 24) % 3 * 10 + noise);
    }
  return f;
}

void draw_target(FrameSet& f, const Box& target) {
  const cv::Rect r(static_cast<int>(target.x - 1), static_cast<int>(target.y - 1),
                   static_cast<int>(target.w), static_cast<int>(target.h));
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const bool stripe = ((y - r.y) / 6) % 2 == 0;
      f.visible.at<cv::Vec3b>(y, x) = stripe ? cv::Vec3b(30, 40, 200) : cv::Vec3b(220, 200, 40);
      f.infrared.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(stripe ? 200 : 180);
    }
}

}  // namespace rgbt::test
