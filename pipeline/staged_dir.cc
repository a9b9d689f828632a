#include "pipeline/staged_dir.h"

#include "core/output_files.h"
#include "core/safe_name.h"
#include "pipeline/output_root.h"

namespace fleetmap::pipeline {

StagedDir::StagedDir(const std::filesystem::path& out_root, const std::string& name,
                     const std::string& digest)
    : root_(out_root),
      name_(name),
      digest_(digest),
      final_(OutputPath(out_root, name)),
      partial_(OutputPath(out_root, "." + name + ".partial")) {
  std::error_code ec;
  std::filesystem::remove_all(partial_, ec);
  std::filesystem::create_directories(partial_, ec);
  if (ec) ThrowWriteError(partial_, ec.message());
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(partial_, ec);
}

void StagedDir::Commit() {
  CheckReplaceable(root_, name_);
  std::error_code ec;
  std::filesystem::remove_all(final_, ec);
  if (ec) ThrowWriteError(final_, ec.message());
  std::filesystem::rename(partial_, final_, ec);
  if (ec) ThrowWriteError(final_, ec.message());
  committed_ = true;
  RecordWritten(root_, name_, digest_);
}

}  // namespace fleetmap::pipeline
