/// @file serial_baud_linux.cpp
/// @brief Any baud rate on Linux through termios2 (BOTHER). Its own file: <asm/termbits.h>
/// cannot be included with <termios.h> (glibc 2.36 has no arbitrary rates of its own).
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include "serial_port.hpp"

namespace clickgo::hw::detail {

bool setCustomBaud(int fd, int baud) {
  struct termios2 tio {};
  if (::ioctl(fd, TCGETS2, &tio) != 0)
    return false;
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  tio.c_ospeed = static_cast<speed_t>(baud);
  tio.c_ispeed = static_cast<speed_t>(baud);
  return ::ioctl(fd, TCSETS2, &tio) == 0;
}

int readBaud(int fd) {
  struct termios2 tio {};
  if (::ioctl(fd, TCGETS2, &tio) != 0)
    return 0;
  return static_cast<int>(tio.c_ospeed);
}

}  // namespace clickgo::hw::detail
