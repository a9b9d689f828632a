// The output layer: names that become files, and an OUT in which fleetmap
// replaces only what it wrote (issue 14).
#include "pipeline/output_root.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/output_files.h"
#include "core/safe_name.h"
#include "tests/test_util.h"
#include "pipeline/staged_dir.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;
using testing_util::ReadFile;
using testing_util::WriteFile;

// The message of the Error `f` throws, "" when it throws none.
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2) << e.what();
    return e.what();
  }
  return "";
}

// One run at a time in a folder: a second claim while the first's lock is
// held is refused at once, naming the holder; the lock goes with its holder.
// Before, two runs started 2.5 s apart mixed their stages in one folder.
TEST(ClaimOutputFolder, RefusesASecondRunWhileTheFirstHoldsTheFolder) {
  const fs::path dir = testing_util::FreshDir("claim_lock");
  {
    const OutputLock first = ClaimOutputFolder(dir / "out", {});
    const std::string why = ErrorOf([&] { (void)ClaimOutputFolder(dir / "out", {}); });
    EXPECT_NE(why.find((dir / "out").string() + ": another fleetmap run is writing into this "
                       "folder (pid " + std::to_string(getpid()) + ", `"),
              std::string::npos)
        << why;
    EXPECT_NE(why.find("wait for it to end, or choose another output folder"), std::string::npos);
  }
  EXPECT_EQ(ErrorOf([&] { (void)ClaimOutputFolder(dir / "out", {}); }), "");
  // The lock file is fleetmap's: a folder holding only it is still empty.
  fs::create_directories(dir / "fresh");
  testing_util::WriteFile(dir / "fresh" / kLockFile, "");
  EXPECT_EQ(ErrorOf([&] { (void)ClaimOutputFolder(dir / "fresh", {}); }), "");
}

TEST(ClaimOutputFolder, TakesANewOrEmptyFolderAndRefusesAFolderOfUserFiles) {
  const fs::path dir = FreshDir("claim");
  (void)ClaimOutputFolder(dir / "new", {});
  EXPECT_TRUE(fs::exists(dir / "new" / kOutputMarker));
  fs::create_directories(dir / "empty");
  (void)ClaimOutputFolder(dir / "empty", {});
  (void)ClaimOutputFolder(dir / "empty", {});  // its own again
  fs::create_directories(dir / "user" / "images");
  WriteFile(dir / "user" / "images" / "DJI_0001.JPG", "photo");
  WriteFile(dir / "user" / "b.txt", "notes");
  const std::string why = ErrorOf([&] { (void)ClaimOutputFolder(dir / "user", {}); });
  EXPECT_NE(why.find("is not empty and fleetmap did not make it (it holds 'b.txt'"),
            std::string::npos) << why;
  EXPECT_FALSE(fs::exists(dir / "user" / kOutputMarker));
  WriteFile(dir / "bad_marker" / kOutputMarker, "{}");
  fs::create_directories(dir / "bad_marker");
  WriteFile(dir / "bad_marker" / kOutputMarker, "{\"x\": 1}");
  EXPECT_NE(ErrorOf([&] { (void)ClaimOutputFolder(dir / "bad_marker", {}); })
                .find("not the record fleetmap keeps of what it wrote"),
            std::string::npos);
}

// A workflow writes its logs into OUT/logs, and makes the folders of the
// files it expects, before fleetmap first runs there (workflow/Snakefile);
// those alone do not make OUT someone else's, and the logs are left as they
// are. A file called logs, or a file deep in a folder, does.
TEST(ClaimOutputFolder, TakesAFolderHoldingOnlyAWorkflowsLogsAndEmptyFolders) {
  const fs::path dir = FreshDir("claim_logs");
  for (const char* d : {"job/logs", "file", "more/logs"}) fs::create_directories(dir / d);
  WriteFile(dir / "job" / "logs" / "plan.log", "error: mission.yaml:3: ...");
  fs::create_directories(dir / "job" / "plan");  // made by Snakemake for plan/waypoints.csv
  fs::create_directories(dir / "job" / "map" / "deeper");
  (void)ClaimOutputFolder(dir / "job", {});
  EXPECT_TRUE(fs::exists(dir / "job" / kOutputMarker));
  EXPECT_TRUE(fs::exists(dir / "job" / "logs" / "plan.log"));
  WriteFile(dir / "file" / "logs", "not a folder");
  fs::create_directories(dir / "nested" / "map" / "deeper");
  WriteFile(dir / "nested" / "map" / "deeper" / "mine.tif", "a file deep down");
  EXPECT_NE(ErrorOf([&] { (void)ClaimOutputFolder(dir / "nested", {}); }).find("(it holds 'map'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { (void)ClaimOutputFolder(dir / "file", {}); })
                .find("is not empty and fleetmap did not make it (it holds 'logs'"),
            std::string::npos);
  WriteFile(dir / "more" / "logs" / "plan.log", "log");
  WriteFile(dir / "more" / "notes.txt", "mine");
  EXPECT_NE(ErrorOf([&] { (void)ClaimOutputFolder(dir / "more", {}); })
                .find("(it holds 'notes.txt'"),
            std::string::npos);
}

TEST(ClaimOutputFolder, RefusesTheRootTheHomeAndTheWorkingFolderAndAnyFolderHoldingAnInput) {
  const fs::path dir = FreshDir("places");
  EXPECT_NE(ErrorOf([] { (void)ClaimOutputFolder("/", {}); }).find("is the root folder"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { (void)ClaimOutputFolder("/tmp/..", {}); }).find("is the root folder"),
            std::string::npos);
  const char* old_home = std::getenv("HOME");
  const std::string saved = old_home ? old_home : "";
  ::setenv("HOME", (dir / "home").c_str(), 1);
  fs::create_directories(dir / "home");
  const std::string home = ErrorOf([&] { (void)ClaimOutputFolder(dir / "home" / ".", {}); });
  if (old_home) ::setenv("HOME", saved.c_str(), 1); else ::unsetenv("HOME");
  EXPECT_NE(home.find("is your home folder"), std::string::npos) << home;
  const fs::path cwd = fs::current_path();
  fs::create_directories(dir / "work");
  fs::current_path(dir / "work");
  const std::string here = ErrorOf([] { (void)ClaimOutputFolder(".", {}); });
  fs::current_path(cwd);
  EXPECT_NE(here.find("is the working folder"), std::string::npos) << here;
  const fs::path mission = WriteFile(dir / "project" / "mission.yaml", "x");
  fs::create_directories(dir / "project");
  WriteFile(mission, "name: x\n");
  for (const fs::path& out : {dir / "project", dir, dir / "project" / ".." / "project"}) {
    const std::string why = ErrorOf([&] { (void)ClaimOutputFolder(out, {mission}); });
    EXPECT_NE(why.find("holds the input " + mission.string()), std::string::npos) << why;
  }
  // A photo folder given as the output folder, and one inside it.
  EXPECT_NE(ErrorOf([&] { (void)ClaimOutputFolder(dir / "project", {dir / "project"}); }), "");
  (void)ClaimOutputFolder(dir / "project" / "out", {mission});  // beside the input is fine
}

TEST(StagedDir, ReplacesOnlyWhatFleetmapWroteAndKeepsAUserFileByteForByte) {
  const fs::path out = FreshDir("stage");
  (void)ClaimOutputFolder(out, {});
  {
    StagedDir plan(out, "plan", "m1");
    WriteFileAtomic(plan.path() / "a.plan", "one");
    plan.Commit();
  }
  EXPECT_EQ(StateOf(out, "plan", "m1"), EntryState::kCurrent);
  EXPECT_EQ(StateOf(out, "plan", "m2"), EntryState::kOtherMission);
  {
    StagedDir plan(out, "plan", "m2");  // fleetmap's own folder: replaced
    WriteFileAtomic(plan.path() / "b.plan", "two");
    plan.Commit();
  }
  EXPECT_FALSE(fs::exists(out / "plan" / "a.plan"));
  EXPECT_EQ(ReadFile(out / "plan" / "b.plan"), "two");
  WriteFile(out / "plan" / "final.docx", "the user's report");
  EXPECT_EQ(StateOf(out, "plan", "m2"), EntryState::kNotOurs);
  const std::string why = ErrorOf([&] {
    StagedDir plan(out, "plan", "m2");
    WriteFileAtomic(plan.path() / "c.plan", "three");
    plan.Commit();
  });
  EXPECT_NE(why.find((out / "plan" / "final.docx").string() + ": fleetmap did not write this"),
            std::string::npos) << why;
  EXPECT_EQ(ReadFile(out / "plan" / "final.docx"), "the user's report");
  EXPECT_EQ(ReadFile(out / "plan" / "b.plan"), "two");
  EXPECT_FALSE(fs::exists(out / ".plan.partial"));
  // A file of fleetmap's that the user changed is kept too.
  fs::remove(out / "plan" / "final.docx");
  WriteFile(out / "plan" / "b.plan", "edited by hand");
  EXPECT_NE(ErrorOf([&] { CheckReplaceable(out, "plan"); }).find("changed since fleetmap wrote it"),
            std::string::npos);
}

// Snakemake touches every output a rule declares when the rule ends: a
// file touched but not changed is still fleetmap's, one changed to other
// bytes of the same size and time is not.
TEST(OutputRecord, AFileOnlyTouchedIsUnchangedAndOneRewrittenIsChanged) {
  const fs::path out = FreshDir("touched");
  (void)ClaimOutputFolder(out, {});
  {
    StagedDir plan(out, "plan", "m1");
    WriteFileAtomic(plan.path() / "a.plan", "four");
    plan.Commit();
  }
  const fs::path a = out / "plan" / "a.plan";
  const auto written = fs::last_write_time(a);
  fs::last_write_time(a, written + std::chrono::seconds(5));
  EXPECT_EQ(StateOf(out, "plan", "m1"), EntryState::kCurrent);
  CheckReplaceable(out, "plan");
  WriteFile(a, "FOUR");  // same size, other bytes, touched as before
  fs::last_write_time(a, written + std::chrono::seconds(5));
  EXPECT_EQ(StateOf(out, "plan", "m1"), EntryState::kNotOurs);
  EXPECT_NE(ErrorOf([&] { CheckReplaceable(out, "plan"); }).find("changed since fleetmap wrote it"),
            std::string::npos);
}

TEST(OutputRecord, StaleEntriesAndOwnedFilesAreTracked) {
  const fs::path out = FreshDir("record");
  (void)ClaimOutputFolder(out, {});
  WriteOwnedFile(out, "summary.json", "{}\n", "m1");
  EXPECT_EQ(StateOf(out, "summary.json", "m1"), EntryState::kCurrent);
  MarkStale(out, {"summary.json", "plan"});
  EXPECT_EQ(StateOf(out, "summary.json", "m1"), EntryState::kStale);
  EXPECT_NE(ErrorOf([&] { RequireCurrentOrAbsent(out, "summary.json", "m1", "rerun"); })
                .find("is stale"), std::string::npos);
  RequireCurrentOrAbsent(out, "plan", "m1", "rerun");  // absent
  RemoveWritten(out, "summary.json");
  EXPECT_EQ(StateOf(out, "summary.json", "m1"), EntryState::kAbsent);
  WriteFile(out / "summary.json", "{\"not\": \"ours\"}");
  EXPECT_NE(ErrorOf([&] { WriteOwnedFile(out, "summary.json", "{}", "m1"); }), "");
  EXPECT_EQ(ReadFile(out / "summary.json"), "{\"not\": \"ours\"}");
  // A file name that is not UTF-8 is recorded and compared like any other.
  fs::create_directories(out / "images");
  WriteFile(out / "images" / "caf\xe9.jpg", "x");
  RecordWritten(out, "images", "m1");
  EXPECT_EQ(StateOf(out, "images", "m1"), EntryState::kCurrent);
}

// A record that cannot be written (a full disk) leaves no file under its
// final name: summary.json, timing.json and plan/ stayed, unrecorded, and
// the same command then failed with "fleetmap did not write this". The
// record's temporary name made a folder fails its write, even for root.
TEST(OutputRecord, AFileWhoseRecordCannotBeWrittenIsNotLeftBehind) {
  const fs::path out = FreshDir("record_full");
  (void)ClaimOutputFolder(out, {});
  const fs::path blocker = out / (std::string(kOutputMarker) + ".partial");
  fs::create_directories(blocker);
  try {
    WriteOwnedFile(out, "summary.json", "{}\n", "m1");
    ADD_FAILURE() << "the record's write did not fail";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 3) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  {
    StagedDir plan(out, "plan", "m1");
    WriteFile(plan.path() / "a.kml", "a");
    EXPECT_THROW(plan.Commit(), Error);
  }
  EXPECT_FALSE(fs::exists(out / "plan"));
  fs::remove(blocker);
  WriteOwnedFile(out, "summary.json", "{}\n", "m1");
  EXPECT_EQ(StateOf(out, "summary.json", "m1"), EntryState::kCurrent);
}

// What a stage recorded when it completed goes with its folder: replaced,
// the folder's record holds none until the stage records it again.
TEST(OutputRecord, AStagesResultIsKeptWithItsFolderUntilTheFolderIsReplaced) {
  const fs::path out = FreshDir("record_result");
  (void)ClaimOutputFolder(out, {});
  fs::create_directories(out / "plan");
  WriteFile(out / "plan" / "a.kml", "a");
  RecordWritten(out, "plan", "m1");
  EXPECT_TRUE(RecordedStageResult(out, "plan", "m1").is_null());
  RecordStageResult(out, "plan", {{"summary", {{"planning", 1}}}});
  EXPECT_EQ(RecordedStageResult(out, "plan", "m1")["summary"]["planning"], 1);
  EXPECT_TRUE(RecordedStageResult(out, "plan", "m2").is_null());
  MarkStale(out, {"plan"});
  EXPECT_TRUE(RecordedStageResult(out, "plan", "m1").is_null());
  RecordWritten(out, "plan", "m1");
  EXPECT_TRUE(RecordedStageResult(out, "plan", "m1").is_null());
}

}  // namespace
}  // namespace fleetmap::pipeline
