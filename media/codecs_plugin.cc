// libagrl_codecs.so: the video and image codecs behind media's
// internal::Codecs (media/internal/codecs.h), on OpenCV's videoio and
// imgcodecs. Loaded by media at the first video or image it writes or reads.

#include <cerrno>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "media/internal/codecs.h"

namespace {

using agrl::media::internal::Codecs;

void* OpenVideo(const std::string& path, double fps, int width, int height) {
  auto* writer = new cv::VideoWriter;
  errno = 0;
  writer->open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
               cv::Size(width, height), true);
  if (writer->isOpened()) return writer;
  const int err = errno;
  delete writer;
  errno = err;
  return nullptr;
}

void WriteVideo(void* writer, const uint8_t* bgr, int width, int height) {
  const cv::Mat frame(height, width, CV_8UC3, const_cast<uint8_t*>(bgr));
  static_cast<cv::VideoWriter*>(writer)->write(frame);
}

void CloseVideo(void* writer) {
  auto* w = static_cast<cv::VideoWriter*>(writer);
  errno = 0;
  w->release();
  const int err = errno;
  delete w;
  errno = err;
}

bool Pixels(const cv::Mat& m, std::vector<uint8_t>* bgr, int* width, int* height) {
  if (m.empty() || m.type() != CV_8UC3) return false;
  const cv::Mat packed = m.isContinuous() ? m : m.clone();
  bgr->assign(packed.data, packed.data + packed.total() * 3);
  *width = packed.cols;
  *height = packed.rows;
  return true;
}

bool LastFrame(const std::string& path, std::vector<uint8_t>* bgr, int* width, int* height) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) return false;
  const double n = cap.get(cv::CAP_PROP_FRAME_COUNT);
  if (n > 1) cap.set(cv::CAP_PROP_POS_FRAMES, n - 1);
  cv::Mat frame, last;
  while (cap.read(frame)) last = frame.clone();  // from the seek point to the end
  return Pixels(last, bgr, width, height);
}

bool Encode(const char* ext, const uint8_t* bgr, int width, int height, int level,
            std::vector<uint8_t>* out) {
  const cv::Mat image(height, width, CV_8UC3, const_cast<uint8_t*>(bgr));
  std::vector<int> params;
  if (level >= 0)
    params = {std::string(ext) == ".jpg" ? cv::IMWRITE_JPEG_QUALITY : cv::IMWRITE_PNG_COMPRESSION,
              level};
  try {
    return cv::imencode(ext, image, *out, params);
  } catch (const cv::Exception&) {
    return false;
  }
}

bool ReadImage(const std::string& path, std::vector<uint8_t>* bgr, int* width, int* height) {
  return Pixels(cv::imread(path, cv::IMREAD_COLOR), bgr, width, height);
}

const Codecs kCodecs = {agrl::media::internal::kCodecsVersion,
                        OpenVideo,
                        WriteVideo,
                        CloseVideo,
                        LastFrame,
                        Encode,
                        ReadImage};

}  // namespace

extern "C" __attribute__((visibility("default"))) const Codecs* agrl_codecs() { return &kCodecs; }
