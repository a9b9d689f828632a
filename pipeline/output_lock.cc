#include "pipeline/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "core/error.h"

namespace fleetmap::pipeline {
namespace fs = std::filesystem;
namespace {

// The holder's description is cut to this many bytes.
constexpr size_t kHolderBytes = 300;

// This process: its id, its command line and when the lock was taken.
std::string ThisRun() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string command((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!command.empty() && command.back() == '\0') command.pop_back();
  for (char& c : command) {
    if (c == '\0') c = ' ';
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  char when[32] = "";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M:%S UTC", &utc);
  std::ostringstream s;
  s << "pid " << getpid() << ", `" << command << "`, since " << when;
  return s.str().substr(0, kHolderBytes);
}

// What the lock file says of the run that holds it.
std::string Holder(int fd) {
  char buf[kHolderBytes + 1] = {};
  const ssize_t n = pread(fd, buf, kHolderBytes, 0);
  std::string text = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text.empty() ? "a process that did not say which" : text;
}

[[noreturn]] void Refuse(const fs::path& out, const std::string& why) {
  throw Error(ErrorSource::kOutput, out.string() + ": " + why, ExitCode::kBadInput);
}

}  // namespace

OutputLock::OutputLock(OutputLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) close(fd_);  // closing the last descriptor releases the lock
}

OutputLock OutputLock::Take(const fs::path& out) {
  const fs::path file = out / kLockFile;
  const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) Refuse(file, std::string("cannot be opened to lock the folder: ") + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = err == EWOULDBLOCK ? Holder(fd) : "";
    close(fd);
    if (err != EWOULDBLOCK) Refuse(file, std::string("cannot be locked: ") + std::strerror(err));
    Refuse(out, "another fleetmap run is writing into this folder (" + holder +
                    "); wait for it to end, or choose another output folder");
  }
  const std::string me = ThisRun() + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    const int err = errno;
    close(fd);
    Refuse(file, std::string("cannot be written: ") + std::strerror(err));
  }
  return OutputLock(fd);
}

}  // namespace fleetmap::pipeline
