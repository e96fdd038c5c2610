// `rgbt-rig convert`: an image folder into a raw container, or a raw container into images.
#pragma once

#include <filesystem>
#include <string>

#include "drivers/camera/raw_container.h"

namespace rgbt::drivers {

struct ConversionSummary {
  std::size_t frames = 0;
  FrameLayout layout;
  bool timestamps = false;
  std::string note;  // said when the conversion is not lossless
};

// The direction follows from which of the two is a folder: a folder `from` becomes the
// container `to`; a container `from` becomes PNG images in the folder `to` (named 00001v.png in
// a folder named "visible", 00001i.png in "infrared", else 00001.png), with timestamps.txt when
// it has timestamps. BGR24, RGB24, GREY and Y16 round-trip exactly; YUYV and UYVY are stored as
// BGR images. `to` must not exist: the result is written beside it and renamed into place.
ConversionSummary convert_recording(const std::filesystem::path& from,
                                    const std::filesystem::path& to, double nominal_fps);

}  // namespace rgbt::drivers
