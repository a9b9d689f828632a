// libFuzzer target: the output layer (issue 14). Each input is a program of
// operations on a sandbox: a user puts files into OUT or edits them, and
// fleetmap claims OUT, commits stage folders, writes and removes its own
// files, marks stale, and names files from hostile ids, with every name
// taken from the input's bytes. After every operation no user file may be
// gone or changed, and nothing may appear beside OUT. fleetmap::Error is an
// allowed answer; any other exception, a crash or a lost file is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "fuzz/fuzz_input.h"
#include "core/error.h"
#include "core/output_files.h"
#include "pipeline/output_root.h"
#include "core/safe_name.h"
#include "pipeline/staged_dir.h"

namespace fs = std::filesystem;

namespace {

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool done() const { return pos_ >= size_; }
  uint8_t Byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::string Text() {
    const size_t n = Byte() % 12;
    std::string s;
    for (size_t i = 0; i < n && !done(); ++i) s += static_cast<char>(Byte());
    return s;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A user's relative path below OUT from the input: any bytes, but kept
// inside the sandbox (the user is careless, not the attacker here), and not
// in OUT's hidden entries (.fleetmap.json, .<stage>.partial), which are
// fleetmap's own, as docs/outputs.md says.
fs::path UserPath(const std::string& text) {
  fs::path p;
  std::string part;
  for (char c : text + '/') {
    if (c != '/' && c != '\0') {
      part += c;
      continue;
    }
    if (!part.empty() && part != "." && part != "..") p /= part;
    part.clear();
  }
  if (!p.empty() && p.begin()->string().front() == '.') return {};
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path sandbox =
      fleetmap::fuzz::WriteInput("sentinel", data, 0).parent_path() / "output_sandbox";
  std::error_code ec;
  fs::remove_all(sandbox, ec);
  fs::create_directories(sandbox, ec);
  const fs::path out = sandbox / "out";
  std::ofstream(sandbox / "outside.txt") << "not fleetmap's";
  std::map<fs::path, std::string> user;  // what must survive, byte for byte
  const std::string names[] = {"plan", "flight", "images", "map", "report", "summary.json"};
  Bytes in(data, size);
  for (int step = 0; step < 24 && !in.done(); ++step) {
    const uint8_t op = in.Byte() % 8;
    try {
      switch (op) {
        case 0: {  // the user puts a file into OUT
          const fs::path rel = UserPath(in.Text());
          if (rel.empty()) break;
          fs::create_directories((out / rel).parent_path(), ec);
          if (ec || fs::exists(out / rel, ec) || !fs::is_directory((out / rel).parent_path(), ec)) {
            break;
          }
          const std::string bytes = "user " + std::to_string(step);
          std::ofstream(out / rel, std::ios::binary) << bytes;
          if (fs::is_regular_file(out / rel, ec)) user[out / rel] = bytes;
          break;
        }
        case 1:
          (void)fleetmap::pipeline::ClaimOutputFolder(out, {sandbox / "mission.yaml"});
          break;
        case 2: {  // a stage commits files whose names come from the input
          const bool hostile = in.Byte() & 1;
          const std::string stage = hostile ? in.Text() : names[in.Byte() % 5];
          fleetmap::pipeline::StagedDir dir(out, stage, in.Text());
          for (int k = in.Byte() % 3; k >= 0; --k) {
            fleetmap::WriteFileAtomic(fleetmap::OutputPath(dir.path(), in.Text()), "fleetmap");
          }
          dir.Commit();
          break;
        }
        case 3:
          fleetmap::pipeline::WriteOwnedFile(out, in.Byte() & 1 ? in.Text() : names[5], "{}", in.Text());
          break;
        case 4:
          fleetmap::pipeline::MarkStale(out, {names[in.Byte() % 6], in.Text()});
          break;
        case 5:
          fleetmap::pipeline::RemoveWritten(out, in.Byte() & 1 ? in.Text() : names[in.Byte() % 6]);
          break;
        case 6: {  // a vehicle id that passes the rule names a file inside
          const std::string id = in.Text();
          if (fleetmap::SafeNameProblem(id).empty()) {
            const fs::path p = fleetmap::OutputPath(out / "plan", id + ".plan");
            if (p.parent_path() != out / "plan") std::abort();
          }
          break;
        }
        case 7: {  // the user edits a file fleetmap wrote: it is theirs now
          const fs::path rel = UserPath(in.Text());
          if (rel.empty() || !fs::is_regular_file(out / rel, ec) || user.count(out / rel)) break;
          std::ofstream(out / rel, std::ios::binary | std::ios::app) << " edited";
          user[out / rel] = Read(out / rel);
          break;
        }
      }
    } catch (const fleetmap::Error&) {
    }
    for (const auto& [path, bytes] : user) {
      if (Read(path) != bytes) std::abort();  // a user's file lost or changed
    }
    for (const fs::directory_entry& e : fs::directory_iterator(sandbox)) {
      const std::string n = e.path().filename().string();
      if (n != "out" && n != "outside.txt") std::abort();  // written beside OUT
    }
    if (Read(sandbox / "outside.txt") != "not fleetmap's") std::abort();
  }
  return 0;
}
