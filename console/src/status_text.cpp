#include "clickgo/console/status_text.hpp"

#include <cmath>

namespace clickgo::console {

QString formatMilliseconds(double seconds) {
  if (!std::isfinite(seconds)) {
    return QStringLiteral("\u2014");
  }
  const double ms = seconds * 1000.0;
  if (ms < 0.1) {
    return QStringLiteral("< 0.1 ms");
  }
  // Round first, so 9.96 ms reads "10 ms" and not "10.0 ms".
  const double tenths = std::round(ms * 10.0) / 10.0;
  if (tenths < 10.0) {
    return QStringLiteral("%1 ms").arg(tenths, 0, 'f', 1);
  }
  return QStringLiteral("%1 ms").arg(std::round(ms), 0, 'f', 0);
}

}  // namespace clickgo::console
