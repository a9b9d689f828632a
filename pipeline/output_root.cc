#include "pipeline/output_root.h"

#include <sys/stat.h>
#include <xxhash.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <vector>
#include <nlohmann/json.hpp>

#include "core/json_text.h"
#include "core/error.h"
#include "core/output_files.h"
#include "core/safe_name.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A file or folder below an entry: its size (-1 for a folder, -2 when it
/// cannot be read), modification time and path.
struct FileState {
  long long size = 0;
  long long mtime = 0;
  fs::path path;
};

/// Every file and folder below an entry, by path relative to it ("" for a
/// top-level file).
using Listing = std::map<std::string, FileState>;

[[noreturn]] void Refuse(const fs::path& out, const std::string& why) {
  throw Error(ErrorSource::kOutput, out.string() + ": " + why, ExitCode::kBadInput);
}

// A relative path as a JSON key that survives any bytes: every byte that is
// not printable ASCII, and '%', as %XX.
std::string KeyOf(const std::string& rel) {
  std::string k;
  for (unsigned char c : rel) {
    if (c >= 0x20 && c < 0x7f && c != '%') {
      k += static_cast<char>(c);
    } else {
      static const char* kHex = "0123456789ABCDEF";
      k += '%';
      k += kHex[c >> 4];
      k += kHex[c & 15];
    }
  }
  return k;
}

void ListInto(const fs::path& p, const std::string& rel, int depth, Listing* listing) {
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0) return;
  const long long mtime = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  if (!S_ISDIR(st.st_mode)) {
    (*listing)[KeyOf(rel)] = {static_cast<long long>(st.st_size), mtime, p};
    return;
  }
  if (!rel.empty()) (*listing)[KeyOf(rel + "/")] = {-1, 0, p};
  std::error_code ec;
  fs::directory_iterator it(p, ec);
  if (ec || depth > 32) {
    (*listing)[KeyOf(rel + "/(unreadable)")] = {-2, 0, p};
    return;
  }
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    ListInto(e.path(), rel.empty() ? name : rel + "/" + name, depth + 1, listing);
  }
}

Listing ListEntry(const fs::path& p) {
  Listing l;
  ListInto(p, "", 0, &l);
  return l;
}

// A digest of the file's bytes (XXH3, 64 bits, as hex); empty when it
// cannot be read. Tools that touch a file without changing it (Snakemake
// touches every output it declares) leave it the same.
std::string ContentDigest(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  XXH3_state_t* state = XXH3_createState();
  XXH3_64bits_reset(state);
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    XXH3_64bits_update(state, buf.data(), static_cast<size_t>(in.gcount()));
  }
  const bool ok = in.eof();
  const XXH64_hash_t h = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  if (!ok) return "";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

json ToJson(const Listing& l) {
  json files = json::object();
  for (const auto& [k, v] : l) {
    files[k] = v.size >= 0
                   ? json::array({v.size, v.mtime, ContentDigest(v.path)})
                   : json::array({v.size, v.mtime});
  }
  return files;
}

// Whether the file is as recorded: the same size, and the same time or,
// when the time differs, the same bytes (records without a digest: the
// time alone).
bool AsRecorded(const FileState& now, const json& r) {
  if (!r.is_array() || r.size() < 2 || r.size() > 3 || r[0] != now.size) return false;
  if (now.size < 0 || r[1] == now.mtime) return true;
  if (r.size() < 3 || !r[2].is_string()) return false;
  const std::string recorded = r[2].get<std::string>();
  return !recorded.empty() && recorded == ContentDigest(now.path);
}

// The first file of `now` that `recorded` does not hold as it is (none when
// all are), and whether it was changed rather than added.
std::optional<std::string> FirstForeign(const Listing& now, const json& recorded, bool* changed) {
  for (const auto& [k, v] : now) {
    if (!recorded.is_object() || !recorded.contains(k)) {
      *changed = false;
      return k;
    }
    if (!AsRecorded(v, recorded[k])) {
      *changed = true;
      return k;
    }
  }
  return std::nullopt;
}

bool Exists(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0;
}

/// The marker as JSON; null when there is none. A marker that is not
/// fleetmap's is refused.
json ReadMarker(const fs::path& out) {
  const fs::path file = out / kOutputMarker;
  if (!Exists(file)) return nullptr;
  std::ifstream in(file, std::ios::binary);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception&) {
    j = nullptr;
  }
  if (!j.is_object() || j.value("written_by", "") != "fleetmap" || !j.contains("entries") ||
      !j["entries"].is_object()) {
    Refuse(file, "not the record fleetmap keeps of what it wrote; fleetmap will not write into " +
                     out.string() + " (move the file away, or choose another output folder)");
  }
  return j;
}

json NewMarker() { return {{"written_by", "fleetmap"}, {"entries", json::object()}}; }

void WriteMarker(const fs::path& out, const json& marker) {
  WriteFileAtomic(out / kOutputMarker, JsonText(marker, 1) + "\n");
}

fs::path Normal(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  fs::path c = fs::weakly_canonical(abs, ec);
  return (ec ? abs : c).lexically_normal();
}

// Whether `inner` is `outer` or lies below it.
bool Within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty() && std::next(o) == outer.end()) break;  // a trailing '/'
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

void RefuseUnlessEmpty(const fs::path& out) {
  std::error_code ec;
  fs::directory_iterator it(out, ec);
  if (ec) Refuse(out, "cannot be read (" + ec.message() + ")");
  std::string first;
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    std::error_code kind;
    const bool logs = name == kLogsFolder && e.is_directory(kind) && !e.is_symlink(kind);
    const bool lock = name == kLockFile && e.is_regular_file(kind) && !e.is_symlink(kind);
    if (logs || lock || HoldsNoFiles(e.path())) continue;
    if (first.empty() || name < first) first = name;
  }
  if (first.empty()) return;
  // An earlier fleetmap kept no record: its folders cannot be told from a
  // user's, so they are not replaced either, but the message says so.
  const bool earlier_fleetmap = Exists(out / "summary.json") && Exists(out / "plan");
  Refuse(out, "is not empty and fleetmap did not make it (it holds '" + KeyOf(first) +
                  "', and no " + kOutputMarker +
                  "); fleetmap writes only into a new or empty folder, or one it made" +
                  (earlier_fleetmap ? " (it looks like the outputs of an earlier fleetmap, "
                                      "which kept no record: remove the folder yourself, or "
                                      "choose another)"
                                    : ""));
}

}  // namespace

bool HoldsNoFiles(const fs::path& folder) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(folder, ec);
  if (ec || !fs::is_directory(st)) return false;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec) || it->is_symlink(ec)) return false;
  }
  return !ec;
}

OutputLock ClaimOutputFolder(const fs::path& out, const std::vector<fs::path>& inputs) {
  if (out.empty()) {
    throw Error(ErrorSource::kOutput, "the output folder is an empty path (-o ''); give fleetmap "
                                      "a folder of its own, e.g. -o out", ExitCode::kBadInput);
  }
  const fs::path abs = Normal(out);
  if (abs == abs.root_path()) Refuse(out, "is the root folder; give fleetmap a folder of its own, e.g. -o out");
  if (const char* home = std::getenv("HOME"); home && *home && Normal(home) == abs) {
    Refuse(out, "is your home folder; give fleetmap a folder of its own, e.g. -o out");
  }
  std::error_code ec;
  if (Normal(fs::current_path(ec)) == abs && !ec) {
    Refuse(out, "is the working folder; give fleetmap a folder of its own, e.g. -o out");
  }
  for (const fs::path& input : inputs) {
    if (input.empty()) continue;
    if (Within(Normal(input), abs)) {
      Refuse(out, "holds the input " + input.string() +
                      "; choose an output folder that holds none of the inputs");
    }
  }
  if (fs::is_directory(abs, ec) && ReadMarker(out).is_null()) RefuseUnlessEmpty(out);
  CheckWritableDir(out);
  OutputLock lock = OutputLock::Take(out);
  // Again under the lock: a run that held it may have written since.
  if (ReadMarker(out).is_null()) {
    RefuseUnlessEmpty(out);
    WriteMarker(out, NewMarker());
  }
  return lock;
}

void CheckReplaceable(const fs::path& out, const std::string& name) {
  const fs::path p = OutputPath(out, name);
  if (!Exists(p)) return;
  const json marker = ReadMarker(out);
  const json* recorded = nullptr;
  if (marker.is_object() && marker["entries"].contains(name)) {
    recorded = &marker["entries"][name]["files"];
  }
  bool changed = false;
  const std::optional<std::string> first =
      FirstForeign(ListEntry(p), recorded ? *recorded : json(nullptr), &changed);
  if (!first) return;
  Refuse(first->empty() ? p : p / *first,
         std::string(changed ? "changed since fleetmap wrote it" : "fleetmap did not write this") +
             ", and would be lost when fleetmap replaces " + p.string() +
             "; move it away, or choose another output folder");
}

void RecordWritten(const fs::path& out, const std::string& name, const std::string& digest) {
  json marker = ReadMarker(out);
  if (marker.is_null()) marker = NewMarker();
  marker["entries"][name] = {
      {"mission_digest", digest}, {"stale", false}, {"files", ToJson(ListEntry(OutputPath(out, name)))}};
  try {
    WriteMarker(out, marker);
  } catch (...) {
    // Unrecorded, it would be a file fleetmap did not write, and block the
    // next run (a full disk at the record's write).
    std::error_code ec;
    fs::remove_all(OutputPath(out, name), ec);
    throw;
  }
}

void RecordStageResult(const fs::path& out, const std::string& name, const json& result) {
  json marker = ReadMarker(out);
  if (marker.is_null() || !marker["entries"].contains(name)) return;
  marker["entries"][name]["stage_result"] = result;
  WriteMarker(out, marker);
}

json RecordedStageResult(const fs::path& out, const std::string& name, const std::string& digest) {
  if (StateOf(out, name, digest) != EntryState::kCurrent) return json();
  const json marker = ReadMarker(out);
  return marker["entries"][name].value("stage_result", json());
}

void MarkStale(const fs::path& out, const std::vector<std::string>& names) {
  json marker = ReadMarker(out);
  if (marker.is_null()) return;
  bool any = false;
  for (const std::string& n : names) {
    if (!marker["entries"].contains(n)) continue;
    marker["entries"][n]["stale"] = true;
    any = true;
  }
  if (any) WriteMarker(out, marker);
}

EntryState StateOf(const fs::path& out, const std::string& name, const std::string& digest) {
  const fs::path p = OutputPath(out, name);
  if (!Exists(p)) return EntryState::kAbsent;
  const json marker = ReadMarker(out);
  if (!marker.is_object() || !marker["entries"].contains(name)) return EntryState::kNotOurs;
  const json& e = marker["entries"][name];
  bool changed = false;
  if (FirstForeign(ListEntry(p), e["files"], &changed)) return EntryState::kNotOurs;
  if (e.value("stale", false)) return EntryState::kStale;
  if (e.value("mission_digest", "") != digest) return EntryState::kOtherMission;
  return EntryState::kCurrent;
}

void RequireCurrentOrAbsent(const fs::path& out, const std::string& name,
                            const std::string& digest, const std::string& rerun) {
  const EntryState s = StateOf(out, name, digest);
  const char* why = nullptr;
  switch (s) {
    case EntryState::kAbsent:
    case EntryState::kCurrent:
      return;
    case EntryState::kStale:
      why = "is stale: it no longer matches the stages before it (a later run made them again, or failed before it made this again)";
      break;
    case EntryState::kOtherMission:
      why = "was made from another mission file";
      break;
    case EntryState::kNotOurs:
      why = "was not written by fleetmap, or changed since";
      break;
  }
  Refuse(OutputPath(out, name), std::string(why) + "; " + rerun);
}

void RemoveWritten(const fs::path& out, const std::string& name) {
  CheckReplaceable(out, name);
  std::error_code ec;
  fs::remove_all(OutputPath(out, name), ec);
  if (ec) throw Error(ErrorSource::kIo, "cannot remove " + OutputPath(out, name).string() + ": " + ec.message(), ExitCode::kIo);
  json marker = ReadMarker(out);
  if (marker.is_null() || !marker["entries"].contains(name)) return;
  marker["entries"].erase(name);
  WriteMarker(out, marker);
}

void WriteOwnedFile(const fs::path& out, const std::string& name, const std::string& content,
                    const std::string& digest) {
  CheckReplaceable(out, name);
  WriteFileAtomic(OutputPath(out, name), content);
  RecordWritten(out, name, digest);
}

}  // namespace fleetmap::pipeline
