// Pixel-format conversion against OpenCV's own, stride handling, MJPEG, and the thermal mappings.
#include "drivers/camera/frame_conversion.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace rgbt::drivers {
namespace {

CameraFrame frame_over(const cv::Mat& m, PixelFormat format, int width) {
  CameraFrame f;
  f.data = m.data;
  f.bytes = static_cast<std::uint32_t>(m.step[0] * static_cast<std::size_t>(m.rows));
  f.width = width;
  f.height = m.rows;
  f.stride = static_cast<std::uint32_t>(m.step[0]);
  f.format = format;
  return f;
}

double max_difference(const cv::Mat& a, const cv::Mat& b) {
  double largest = 0.0;
  cv::minMaxLoc(cv::abs(a - b), nullptr, &largest);
  return largest;
}

TEST(FrameConversion, PackedYuvMatchesOpenCvWithPaddedLines) {
  cv::Mat padded(48, 64 * 2 + 16, CV_8UC1);
  cv::randu(padded, 16, 240);
  const cv::Mat packed = padded(cv::Rect(0, 0, 64 * 2, 48)).clone().reshape(2, 48);
  for (const auto& [format, code] : {std::pair{PixelFormat::yuyv, cv::COLOR_YUV2BGR_YUYV},
                                     std::pair{PixelFormat::uyvy, cv::COLOR_YUV2BGR_UYVY}}) {
    cv::Mat expected;
    cv::cvtColor(packed, expected, code);
    cv::Mat bgr(48, 64, CV_8UC3);
    to_bgr(frame_over(padded, format, 64), bgr);
    EXPECT_LE(max_difference(bgr, expected), 2.0) << to_string(format);
  }
}

TEST(FrameConversion, RgbBgrAndGrey) {
  cv::Mat rgb(10, 12, CV_8UC3);
  cv::randu(rgb, 0, 256);
  cv::Mat bgr(10, 12, CV_8UC3);
  to_bgr(frame_over(rgb, PixelFormat::rgb24, 12), bgr);
  cv::Mat swapped;
  cv::cvtColor(rgb, swapped, cv::COLOR_RGB2BGR);
  EXPECT_EQ(max_difference(bgr, swapped), 0.0);
  to_bgr(frame_over(rgb, PixelFormat::bgr24, 12), bgr);
  EXPECT_EQ(max_difference(bgr, rgb), 0.0);
  cv::Mat grey(10, 12, CV_8UC1, cv::Scalar(77));
  to_bgr(frame_over(grey, PixelFormat::grey, 12), bgr);
  EXPECT_EQ(bgr.at<cv::Vec3b>(5, 5), cv::Vec3b(77, 77, 77));
}

TEST(FrameConversion, MjpegDecodesAndACorruptFrameIsAnError) {
  cv::Mat image(32, 48, CV_8UC3, cv::Scalar(10, 120, 230));
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg);
  CameraFrame f;
  f.data = jpeg.data();
  f.bytes = static_cast<std::uint32_t>(jpeg.size());
  f.width = 48;
  f.height = 32;
  f.format = PixelFormat::mjpeg;
  cv::Mat bgr(32, 48, CV_8UC3);
  to_bgr(f, bgr);
  EXPECT_LE(max_difference(bgr, image), 4.0);
  std::vector<std::uint8_t> garbage(100, 0x55);
  f.data = garbage.data();
  f.bytes = 100;
  EXPECT_THROW(to_bgr(f, bgr), std::runtime_error);
  f.bytes = 0;  // an empty buffer, on which cv::imdecode asserts (found by fuzzing)
  EXPECT_THROW(to_bgr(f, bgr), std::runtime_error);
}

TEST(FrameConversion, AShortFrameOrAWrongBufferIsAnError) {
  cv::Mat yuyv(8, 16, CV_8UC2, cv::Scalar(128, 128));
  CameraFrame f = frame_over(yuyv, PixelFormat::yuyv, 16);
  f.bytes /= 2;
  cv::Mat bgr(8, 16, CV_8UC3);
  EXPECT_THROW(to_bgr(f, bgr), std::runtime_error);
  cv::Mat small(4, 4, CV_8UC3);
  EXPECT_THROW(to_bgr(frame_over(yuyv, PixelFormat::yuyv, 16), small), std::runtime_error);
}

TEST(ThermalConverter, FixedRangeMapsLinearly) {
  cv::Mat raw(1, 3, CV_16UC1);
  raw.at<std::uint16_t>(0, 0) = 1000;
  raw.at<std::uint16_t>(0, 1) = 1500;
  raw.at<std::uint16_t>(0, 2) = 2600;
  ThermalMapping mapping;
  mapping.mode = ThermalMapping::Mode::fixed;
  mapping.low = 1000;
  mapping.high = 2000;
  ThermalConverter converter(mapping);
  cv::Mat grey(1, 3, CV_8UC1);
  converter.convert(frame_over(raw, PixelFormat::y16, 3), grey);
  EXPECT_EQ(grey.at<std::uint8_t>(0, 0), 0);
  EXPECT_NEAR(grey.at<std::uint8_t>(0, 1), 127.5, 0.5);  // half way, rounded either way
  EXPECT_EQ(grey.at<std::uint8_t>(0, 2), 255);
}

TEST(ThermalConverter, AutomaticGainFollowsPercentilesSmoothly) {
  cv::Mat raw(100, 100, CV_16UC1);
  cv::randu(raw, 3000, 4000);
  ThermalConverter converter;
  cv::Mat grey(100, 100, CV_8UC1);
  converter.convert(frame_over(raw, PixelFormat::y16, 100), grey);
  EXPECT_NEAR(converter.low(), 3010, 20);
  EXPECT_NEAR(converter.high(), 3990, 20);
  // The scene warms by 1000 counts at once: the range moves a tenth of the way per frame.
  raw += 1000;
  converter.convert(frame_over(raw, PixelFormat::y16, 100), grey);
  EXPECT_NEAR(converter.low(), 3110, 20);
  for (int k = 0; k < 60; ++k) converter.convert(frame_over(raw, PixelFormat::y16, 100), grey);
  EXPECT_NEAR(converter.low(), 4010, 25);
}

}  // namespace
}  // namespace rgbt::drivers
