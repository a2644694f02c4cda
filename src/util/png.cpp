#include "util/png.hpp"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "util/error.hpp"

namespace sa {

void png_write(const std::string& path, const Image& img) {
  const auto fail = [&path](const std::string& why) { throw RuntimeError("cannot write PNG '" + path + "': " + why); };
  if (img.width <= 0 || img.height <= 0 ||
      img.rgb.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3)
    fail("image is " + std::to_string(img.width) + "x" + std::to_string(img.height) + " with " +
         std::to_string(img.rgb.size()) + " bytes, expected width*height*3 > 0");

  // Same directory as the target, so rename() is atomic; the pid keeps parallel writers apart.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail(std::string("cannot create '") + tmp + "': " + std::strerror(errno));

  // The simplified libpng API reports errors by return value instead of longjmp, which would
  // skip C++ destructors.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(img.width);
  png.height = static_cast<png_uint_32>(img.height);
  png.format = PNG_FORMAT_RGB;
  errno = 0;
  const bool written = png_image_write_to_stdio(&png, f, 0, img.rgb.data(), 0, nullptr) != 0;
  const int write_errno = errno;  // fwrite's reason (ENOSPC, EFBIG), if the system set one
  const std::string png_msg = png.message;
  png_image_free(&png);
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    const std::string why =
        !written ? "libpng: " + png_msg + (write_errno ? ": " + std::string(std::strerror(write_errno)) : "")
                 : std::string(std::strerror(errno));
    std::remove(tmp.c_str());
    fail(why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    fail("rename from '" + tmp + "': " + why);
  }
}

}  // namespace sa
