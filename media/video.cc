#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "base/atomic_file.h"
#include "base/printable.h"
#include "media/internal/codecs.h"
#include "media/media.h"

namespace agrl::media {
namespace {

std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted.store(true); }

uint32_t Be32(const std::string& s, size_t at) {
  return (static_cast<uint32_t>(static_cast<uint8_t>(s[at])) << 24) |
         (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<uint8_t>(s[at + 3]));
}
uint64_t Be64(const std::string& s, size_t at) {
  return (static_cast<uint64_t>(Be32(s, at)) << 32) | Be32(s, at + 4);
}
void Put32(std::string& s, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>(v >> (24 - 8 * k));
}
void Put64(std::string& s, size_t at, uint64_t v) {
  Put32(s, at, static_cast<uint32_t>(v >> 32));
  Put32(s, at + 4, static_cast<uint32_t>(v));
}

struct Box {
  size_t start, size, header;
  std::string type;
};

std::vector<Box> Boxes(const std::string& s, size_t begin, size_t end) {
  std::vector<Box> out;
  for (size_t at = begin; at + 8 <= end;) {
    uint64_t size = Be32(s, at);
    size_t header = 8;
    if (size == 1) {
      size = Be64(s, at + 8);
      header = 16;
    } else if (size == 0) {
      size = end - at;
    }
    if (size < header || at + size > end) break;
    out.push_back(Box{at, static_cast<size_t>(size), header, s.substr(at + 4, 4)});
    at += size;
  }
  return out;
}

// Adds delta to every chunk offset (stco, co64) inside the box range.
void ShiftOffsets(std::string& s, size_t begin, size_t end, uint64_t delta) {
  for (const Box& b : Boxes(s, begin, end)) {
    size_t body = b.start + b.header;
    if (b.type == "trak" || b.type == "mdia" || b.type == "minf" || b.type == "stbl" ||
        b.type == "moov") {
      ShiftOffsets(s, body, b.start + b.size, delta);
    } else if (b.type == "stco" || b.type == "co64") {
      uint32_t n = Be32(s, body + 4);
      size_t width = b.type == "stco" ? 4 : 8;
      for (uint32_t i = 0; i < n; ++i) {
        size_t at = body + 8 + i * width;
        if (at + width > b.start + b.size) break;
        if (width == 4) {
          Put32(s, at, static_cast<uint32_t>(Be32(s, at) + delta));
        } else {
          Put64(s, at, Be64(s, at) + delta);
        }
      }
    }
  }
}

}  // namespace

void InstallInterruptHandler() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);   // a closed SSH connection: finish as on Ctrl-C
  sigaction(SIGUSR1, &sa, nullptr);  // what cluster schedulers send before a time limit
}

bool Interrupted() { return g_interrupted.load(); }

namespace {

// BGR pixels as an RGB image.
render::Image FromBgr(std::vector<uint8_t>& bgr, int width, int height) {
  render::Image out;
  out.width = width;
  out.height = height;
  out.rgb.resize(static_cast<size_t>(width) * height * 3);
  cv::Mat rgb(height, width, CV_8UC3, out.rgb.data());
  cv::cvtColor(cv::Mat(height, width, CV_8UC3, bgr.data()), rgb, cv::COLOR_BGR2RGB);
  return out;
}

}  // namespace

render::Image LastVideoFrame(const std::string& path) {
  std::vector<uint8_t> bgr;
  int width = 0, height = 0;
  if (!internal::LoadCodecs().last_frame(path, &bgr, &width, &height)) return {};
  return FromBgr(bgr, width, height);
}

void FastStart(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MediaError("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  std::vector<Box> top = Boxes(s, 0, s.size());
  int moov = -1, mdat = -1;
  for (size_t i = 0; i < top.size(); ++i) {
    if (top[i].type == "moov") moov = static_cast<int>(i);
    if (top[i].type == "mdat" && mdat < 0) mdat = static_cast<int>(i);
  }
  if (moov < 0 || mdat < 0)  // the encoder stopped before its index: not a playable file
    throw MediaError(path + " is incomplete (no " + std::string(moov < 0 ? "moov" : "mdat") +
                     " box): the encoder could not write all of it");
  if (moov < mdat) return;  // already streamable
  std::string moov_box = s.substr(top[moov].start, top[moov].size);
  ShiftOffsets(moov_box, 0, moov_box.size(), moov_box.size());
  std::string out;
  out.reserve(s.size());
  // Boxes before mdat (ftyp, free), then moov, then the rest without moov.
  for (int i = 0; i < mdat; ++i) out += s.substr(top[i].start, top[i].size);
  out += moov_box;
  for (size_t i = static_cast<size_t>(mdat); i < top.size(); ++i)
    if (static_cast<int>(i) != moov) out += s.substr(top[i].start, top[i].size);
  try {
    base::WriteFileBytes(path, out.data(), out.size());  // never through a link
  } catch (const base::WriteError& e) {
    throw MediaError(e.what());
  }
}

void WritePng(const std::string& path, const render::Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  // Encoded in memory, then written by WriteFileBytes (OpenCV's imwrite
  // does not report a failed write).
  std::vector<uint8_t> png;
  const bool ok = internal::LoadCodecs().encode(".png", bgr.data, bgr.cols, bgr.rows, -1, &png);
  if (!ok) throw MediaError("cannot write " + base::Printable(path) + ": the PNG encoder failed");
  try {
    base::WriteFileBytes(path, png.data(), png.size());
  } catch (const base::WriteError& e) {
    throw MediaError(e.what());
  }
}

render::Image ReadPng(const std::string& path) {
  std::vector<uint8_t> bgr;
  int width = 0, height = 0;
  if (!internal::LoadCodecs().read_image(path, &bgr, &width, &height)) return {};
  return FromBgr(bgr, width, height);
}

}  // namespace agrl::media
