#include <charconv>
#include <cmath>
#include <cstring>
#include <vector>

#include "project_cli.hpp"

namespace clickgo::tools {
namespace {

constexpr size_t kChunk = 1 << 20;

bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

/// Parses "u v" (spaces or tabs around and between, optional trailing CR).
bool parseLine(const char* begin, const char* end, double& u, double& v) {
  const char* p = begin;
  while (p < end && isBlank(*p)) {
    ++p;
  }
  auto r1 = std::from_chars(p, end, u);
  if (r1.ec != std::errc() || r1.ptr == end || !isBlank(*r1.ptr)) {
    return false;
  }
  p = r1.ptr;
  while (p < end && isBlank(*p)) {
    ++p;
  }
  auto r2 = std::from_chars(p, end, v);
  if (r2.ec != std::errc()) {
    return false;
  }
  p = r2.ptr;
  while (p < end && isBlank(*p)) {
    ++p;
  }
  return p == end;
}

class Output {
 public:
  explicit Output(std::FILE* out) : out_(out) { buf_.resize(kChunk + 256); }
  ~Output() { flush(); }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  void refused() { append("nan nan\n", 8); }
  void point(double x, double y) {
    if (!(std::abs(x) < 1e12) || !(std::abs(y) < 1e12)) {
      refused();
      return;
    }
    reserve();
    char* p = buf_.data() + used_;
    char* const end = buf_.data() + buf_.size();
    p = std::to_chars(p, end, x, std::chars_format::fixed, 6).ptr;
    *p++ = ' ';
    p = std::to_chars(p, end, y, std::chars_format::fixed, 6).ptr;
    *p++ = '\n';
    used_ = static_cast<size_t>(p - buf_.data());
  }
  void flush() {
    if (used_ > 0) {
      std::fwrite(buf_.data(), 1, used_, out_);
      used_ = 0;
    }
    std::fflush(out_);
  }

 private:
  void reserve() {
    if (used_ >= kChunk) {
      std::fwrite(buf_.data(), 1, used_, out_);
      used_ = 0;
    }
  }
  void append(const char* s, size_t n) {
    reserve();
    std::memcpy(buf_.data() + used_, s, n);
    used_ += n;
  }

  std::FILE* out_;
  std::vector<char> buf_;
  size_t used_ = 0;
};

}  // namespace

BatchStats runBatch(const core::Projector& projector, std::FILE* in, std::FILE* out, std::FILE* err,
                    std::uint64_t max_warnings) {
  BatchStats stats;
  Output output(out);
  std::vector<char> buf(kChunk);
  size_t kept = 0;  // bytes of an incomplete line carried over from the previous read

  auto handle = [&](const char* b, const char* e) {
    ++stats.lines;
    double u = 0.0;
    double v = 0.0;
    if (!parseLine(b, e, u, v)) {
      ++stats.malformed;
      if (stats.malformed <= max_warnings) {
        std::fprintf(err, "clickgo-project: warning: line %llu: expected \"u v\", wrote nan nan\n",
                     static_cast<unsigned long long>(stats.lines));
      }
      output.refused();
      return;
    }
    const core::FloorHit hit = projector.pixelToFloor(core::Pixel{u, v});
    if (hit.ok()) {
      ++stats.projected;
      output.point(hit.point_m.x(), hit.point_m.y());
    } else {
      ++stats.refused;
      output.refused();
    }
  };

  while (true) {
    if (kept == buf.size()) {  // a single line longer than the buffer: grow
      buf.resize(buf.size() * 2);
    }
    const size_t got = std::fread(buf.data() + kept, 1, buf.size() - kept, in);
    const size_t avail = kept + got;
    const char* p = buf.data();
    const char* const end = buf.data() + avail;
    while (true) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
      if (nl == nullptr) {
        break;
      }
      handle(p, nl);
      p = nl + 1;
    }
    kept = static_cast<size_t>(end - p);
    if (got == 0) {
      if (kept > 0) {  // last line without a newline
        handle(p, end);
      }
      break;
    }
    std::memmove(buf.data(), p, kept);
  }
  output.flush();
  if (stats.malformed > max_warnings) {
    std::fprintf(err, "clickgo-project: warning: %llu malformed lines in all (nan nan written)\n",
                 static_cast<unsigned long long>(stats.malformed));
  }
  return stats;
}

}  // namespace clickgo::tools
