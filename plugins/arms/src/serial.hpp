// A POSIX serial port (termios) for the controllers on an RS-232 link (the UMI RT100): raw mode,
// 8 data bits, no parity, one stop bit, no flow control, every read and write bounded by a
// timeout (poll). Errors are BackendErrors naming the device ("serial device /dev/ttyUSB0: No
// such file or directory").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace graspflow::arms {

class SerialPort {
 public:
  // Opens `device` (a tty, or a pty slave in the tests) for exclusive use and sets it raw, 8N1,
  // at `baud` (1200 ... 115200). BackendError when it cannot be opened or configured, or when
  // another process has it open through this class.
  SerialPort(const std::string& device, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  const std::string& device() const { return device_; }
  // Writes all n bytes (and waits until they left the output queue) or throws.
  void write_all(const std::uint8_t* data, std::size_t n, double timeout_s);
  // Reads exactly n bytes or throws: a timeout names how many of them came.
  void read_exact(std::uint8_t* data, std::size_t n, double timeout_s);
  // Up to n bytes that arrive within timeout_s (0 when none); throws only on a device error.
  std::size_t read_some(std::uint8_t* data, std::size_t n, double timeout_s);
  // Discards whatever has been received and not read.
  void flush_input() noexcept;

 private:
  std::string device_;
  int fd_ = -1;
};

}  // namespace graspflow::arms
