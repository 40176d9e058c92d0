#include "fake_ur.hpp"

#include <boost/asio/read.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/streambuf.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <regex>
#include <sstream>

#include "rtde.hpp"

namespace graspflow::arms::fakes {

namespace asio = boost::asio;
using boost::system::error_code;

Listener::Listener(std::function<void(Socket&)> serve) : acceptor_(io_), serve_(std::move(serve)) {
  const asio::ip::tcp::endpoint ep(asio::ip::make_address("127.0.0.1"), 0);
  acceptor_.open(ep.protocol());
  acceptor_.set_option(asio::ip::tcp::acceptor::reuse_address(true));
  acceptor_.bind(ep);
  acceptor_.listen();
  port_ = acceptor_.local_endpoint().port();
  thread_ = std::thread([this] {
    while (!stopping_) {
      Socket s(io_);
      error_code ec;
      acceptor_.accept(s, ec);
      if (ec || stopping_) break;
      ++connections_;
      try {
        serve_(s);
      } catch (const std::exception&) {
        // the client went away: serve the next one
      }
      s.close(ec);
    }
  });
}

Listener::~Listener() {
  stopping_ = true;
  error_code ec;
  // Wake a blocking accept with a connection of our own.
  {
    asio::io_context io;
    Socket wake(io);
    wake.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port_), ec);
  }
  acceptor_.close(ec);
  if (thread_.joinable()) thread_.join();
}

FakeUrController::FakeUrController(FakeUrOptions options) : opt_(std::move(options)), q_(opt_.initial_q) {
  script_ = std::make_unique<Listener>([this](Listener::Socket& s) { serve_script(s); });
  rtde_ = std::make_unique<Listener>([this](Listener::Socket& s) { serve_rtde(s); });
  dashboard_ = std::make_unique<Listener>([this](Listener::Socket& s) { serve_dashboard(s); });
}

FakeUrController::~FakeUrController() {
  stopping_ = true;
  script_.reset();
  rtde_.reset();
  dashboard_.reset();
  if (program_thread_.joinable()) program_thread_.join();
}

std::vector<std::string> FakeUrController::script_connections() const {
  std::lock_guard<std::mutex> l(mutex_);
  return scripts_;
}
std::vector<std::uint8_t> FakeUrController::rtde_requests() const {
  std::lock_guard<std::mutex> l(mutex_);
  return rtde_requests_;
}
std::string FakeUrController::rtde_setup_payload() const {
  std::lock_guard<std::mutex> l(mutex_);
  return rtde_setup_;
}
std::vector<std::string> FakeUrController::dashboard_commands() const {
  std::lock_guard<std::mutex> l(mutex_);
  return dashboard_lines_;
}
std::array<double, 6> FakeUrController::q() const {
  std::lock_guard<std::mutex> l(mutex_);
  return q_;
}

// Reads a program until its closing "end" line (or EOF), like the controller, which runs a
// program only once all of it has arrived.
void FakeUrController::serve_script(Listener::Socket& s) {
  std::size_t index;
  {
    std::lock_guard<std::mutex> l(mutex_);
    index = scripts_.size();
    scripts_.emplace_back();
  }
  std::string buf;
  char chunk[4096];
  for (;;) {
    error_code ec;
    std::size_t want = sizeof chunk;
    if (opt_.drop_after_bytes >= 0) {
      const long left = opt_.drop_after_bytes - static_cast<long>(buf.size());
      if (left <= 0) {
        // Reset (RST) rather than close: the client's next write or read fails.
        s.set_option(asio::socket_base::linger(true, 0), ec);
        s.close(ec);
        return;
      }
      want = std::min<std::size_t>(want, static_cast<std::size_t>(left));
    }
    const std::size_t n = s.read_some(asio::buffer(chunk, want), ec);
    buf.append(chunk, n);
    {
      std::lock_guard<std::mutex> l(mutex_);
      scripts_[index] = buf;
    }
    if (ec) return;
    if (buf.size() >= 4 && buf.compare(0, 4, "def ") == 0 && buf.find("\nend\n") != std::string::npos) {
      run_program(buf);
      // Keep the connection open (the real secondary interface streams state) until the
      // client closes it; poll so the fake can shut down.
      s.non_blocking(true, ec);
      while (!stopping_) {
        s.read_some(asio::buffer(chunk), ec);
        if (ec && ec != asio::error::would_block && ec != asio::error::try_again) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      return;
    }
  }
}

void FakeUrController::run_program(const std::string& program) {
  // The last servoj target is where the program leaves the arm.
  static const std::regex servoj(R"(servoj\(\[([^\]]*)\])");
  std::array<double, 6> target{};
  bool has_target = false;
  for (std::sregex_iterator it(program.begin(), program.end(), servoj), end; it != end; ++it) {
    std::stringstream ss((*it)[1].str());
    std::string v;
    for (int j = 0; j < 6 && std::getline(ss, v, ','); ++j) target[j] = std::stod(v);
    has_target = true;
  }
  if (program_thread_.joinable()) program_thread_.join();
  {
    std::lock_guard<std::mutex> l(mutex_);
    runtime_state_ = 2;  // playing
    playing_ = true;
    safety_mode_ = opt_.safety_mode_while_playing;
  }
  program_thread_ = std::thread([this, target, has_target] {
    std::this_thread::sleep_for(std::chrono::duration<double>(opt_.play_time));
    std::lock_guard<std::mutex> l(mutex_);
    if (has_target && safety_mode_ == 1) q_ = target;
    runtime_state_ = 1;  // stopped
    playing_ = false;
  });
}

void FakeUrController::serve_rtde(Listener::Socket& s) {
  auto read_pkg = [&](rtde::Package& p) {
    unsigned char h[3];
    asio::read(s, asio::buffer(h, 3));
    const std::size_t size = (static_cast<std::size_t>(h[0]) << 8) | h[1];
    p.type = h[2];
    p.payload.assign(size - 3, '\0');
    if (size > 3) asio::read(s, asio::buffer(&p.payload[0], size - 3));
  };
  const std::uint8_t recipe = 1;
  for (;;) {  // requests until start
    rtde::Package p;
    read_pkg(p);
    {
      std::lock_guard<std::mutex> l(mutex_);
      rtde_requests_.push_back(p.type);
      if (p.type == rtde::kSetupOutputs) rtde_setup_ = p.payload;
    }
    std::string reply;
    if (p.type == rtde::kRequestProtocolVersion) {
      rtde::Reader r(p.payload);
      rtde::put_u8(reply, r.u16() == 2 ? 1 : 0);
    } else if (p.type == rtde::kSetupOutputs) {
      rtde::Reader r(p.payload);
      r.f64();
      const std::string vars = r.rest();
      rtde::put_u8(reply, recipe);
      reply += vars == rtde::kOutputs ? std::string(rtde::kOutputTypes) : std::string("NOT_FOUND");
    } else if (p.type == rtde::kStart) {
      rtde::put_u8(reply, 1);
    } else {
      continue;
    }
    asio::write(s, asio::buffer(rtde::encode(p.type, reply)));
    if (p.type == rtde::kStart) break;
  }
  // Stream state every 4 ms until the client leaves or the fake stops.
  double t = 0;
  while (!stopping_) {
    rtde::State st;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (opt_.drop_rtde_while_playing && playing_) {
        error_code ec;
        s.set_option(asio::socket_base::linger(true, 0), ec);
        s.close(ec);
        return;
      }
      st.q = q_;
      st.runtime_state = runtime_state_;
      st.safety_mode = safety_mode_;
    }
    st.timestamp = t += 0.004;
    asio::write(s, asio::buffer(rtde::encode(rtde::kDataPackage, rtde::encode_state(st, recipe))));
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
}

void FakeUrController::serve_dashboard(Listener::Socket& s) {
  asio::write(s, asio::buffer(std::string("Connected: Universal Robots Dashboard Server\n")));
  asio::streambuf buf;
  for (int i = 0; i < 1000 && !stopping_; ++i) {
    asio::read_until(s, buf, '\n');
    std::istream is(&buf);
    std::string line;
    std::getline(is, line);
    {
      std::lock_guard<std::mutex> l(mutex_);
      dashboard_lines_.push_back(line);
    }
    std::string reply;
    if (line == "robotmode") reply = "Robotmode: " + opt_.robot_mode;
    else if (line == "stop") reply = "Stopped";
    else reply = "could not understand: '" + line + "'";
    asio::write(s, asio::buffer(reply + "\n"));
  }
}

FakeRobotiq::FakeRobotiq(FakeRobotiqOptions options) : opt_(options) {
  listener_ = std::make_unique<Listener>([this](Listener::Socket& s) { serve(s); });
}

std::vector<std::string> FakeRobotiq::lines() const {
  std::lock_guard<std::mutex> l(mutex_);
  return lines_;
}

void FakeRobotiq::serve(Listener::Socket& s) {
  asio::streambuf buf;
  for (int i = 0; i < 100000; ++i) {
    asio::read_until(s, buf, '\n');
    std::istream is(&buf);
    std::string line;
    std::getline(is, line);
    asio::write(s, asio::buffer(handle(line) + "\n"));
  }
}

std::string FakeRobotiq::handle(const std::string& line) {
  std::lock_guard<std::mutex> l(mutex_);
  lines_.push_back(line);
  std::istringstream is(line);
  std::string verb, var;
  is >> verb >> var;
  auto reg = [&](const std::string& v) -> int* {
    if (v == "ACT") return &act_;
    if (v == "GTO") return &gto_;
    if (v == "POS") return &pre_;  // SET POS writes the request; GET POS reads the actual position
    if (v == "SPE") return &spe_;
    if (v == "FOR") return &for_;
    return nullptr;
  };
  if (verb == "SET") {
    int value;
    int* r = reg(var);
    if (!r || !(is >> value) || value < 0 || value > 255) return "?";
    *r = value;
    if (var == "ACT" && value == 1 && !opt_.never_activates) sta_ = 3;
    if (var == "POS" || var == "GTO") {
      obj_ = 0;  // moving, settles after a few polls
      polls_since_move_ = 0;
    }
    return "ack";
  }
  if (verb == "GET") {
    // Motion settles on the second OBJ poll after a request.
    if (var == "OBJ" && obj_ == 0 && gto_ == 1 && ++polls_since_move_ >= 2) {
      if (opt_.object_pos >= 0 && pre_ > opt_.object_pos && pre_ > pos_) {
        pos_ = static_cast<int>(opt_.object_pos);
        obj_ = 2;  // stopped on an object while closing
      } else {
        pos_ = pre_;
        obj_ = 3;
      }
    }
    if (var == "STA") return "STA " + std::to_string(sta_);
    if (var == "OBJ") return "OBJ " + std::to_string(obj_);
    if (var == "POS") return "POS " + std::to_string(pos_);
    if (var == "PRE") return "PRE " + std::to_string(pre_);
    if (var == "ACT") return "ACT " + std::to_string(act_);
    if (var == "GTO") return "GTO " + std::to_string(gto_);
    return "?";
  }
  return "?";
}

}  // namespace graspflow::arms::fakes
