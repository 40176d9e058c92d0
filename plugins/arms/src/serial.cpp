#include "serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "arm_backend.hpp"

namespace graspflow::arms {

namespace {
using Clock = std::chrono::steady_clock;

speed_t baud_constant(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return B0;
  }
}

// Milliseconds left until `deadline`, for poll (at least 0).
int ms_left(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left > 0 ? static_cast<int>(left) : 0;
}
Clock::time_point after(double s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

SerialPort::SerialPort(const std::string& device, int baud) : device_(device) {
  const speed_t speed = baud_constant(baud);
  if (speed == B0) throw BackendError("serial device " + device_ + ": unsupported baud rate " + std::to_string(baud));
  // Non-blocking: poll bounds every wait; O_NOCTTY: the robot's line must not become our
  // controlling terminal.
  fd_ = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw BackendError("serial device " + device_ + ": " + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw BackendError("serial device " + device_ + ": " + what + ": " + reason);
  };
  if (!isatty(fd_)) {
    errno = ENOTTY;
    fail("not a serial device");
  }
  // One process per robot: a second client would interleave its frames with ours.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) errno = EBUSY;
    fail("in use by another process");
  }
  termios t{};
  if (tcgetattr(fd_, &t) != 0) fail("cannot read its settings");
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed) != 0 || cfsetospeed(&t, speed) != 0) fail("cannot set " + std::to_string(baud) + " baud");
  if (tcsetattr(fd_, TCSANOW, &t) != 0) fail("cannot set raw 8N1 mode");
  tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialPort::write_all(const std::uint8_t* data, std::size_t n, double timeout_s) {
  const auto deadline = after(timeout_s);
  std::size_t sent = 0;
  while (sent < n) {
    const ssize_t k = ::write(fd_, data + sent, n - sent);
    if (k > 0) {
      sent += static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw BackendError("serial device " + device_ + ": write failed: " + std::strerror(errno));
    pollfd p{fd_, POLLOUT, 0};
    if (ms_left(deadline) == 0 || ::poll(&p, 1, ms_left(deadline)) == 0)
      throw BackendError("serial device " + device_ + ": write timed out after " + std::to_string(timeout_s) + " s (" +
                         std::to_string(sent) + " of " + std::to_string(n) + " bytes written)");
  }
}

std::size_t SerialPort::read_some(std::uint8_t* data, std::size_t n, double timeout_s) {
  const auto deadline = after(timeout_s);
  for (;;) {
    const ssize_t k = ::read(fd_, data, n);
    if (k > 0) return static_cast<std::size_t>(k);
    if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw BackendError("serial device " + device_ + ": read failed: " + std::strerror(errno));
    // k == 0 on a pty whose other side closed: nothing arrives any more; wait out the timeout.
    const int left = ms_left(deadline);
    if (left == 0) return 0;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, left);
    if (r == 0) return 0;
    if (r > 0 && (p.revents & (POLLHUP | POLLERR)) && !(p.revents & POLLIN)) {
      // The line hung up (a pty without its master, a pulled USB adapter): report it as silence.
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(left, 5)));
    }
  }
}

void SerialPort::read_exact(std::uint8_t* data, std::size_t n, double timeout_s) {
  const auto deadline = after(timeout_s);
  std::size_t got = 0;
  while (got < n) {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    const std::size_t k = left > 0 ? read_some(data + got, n - got, left) : 0;
    if (k == 0)
      throw BackendError("serial device " + device_ + ": no answer within " + std::to_string(timeout_s) + " s (" +
                         std::to_string(got) + " of " + std::to_string(n) + " bytes received)");
    got += k;
  }
}

void SerialPort::flush_input() noexcept { tcflush(fd_, TCIFLUSH); }

}  // namespace graspflow::arms
