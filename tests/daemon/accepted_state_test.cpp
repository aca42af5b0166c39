// restore_accepted: which of the file and the state directory ptzcovd starts from, on a real
// state directory.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/accepted_state.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/test/process.hpp"

namespace ptzcov {
namespace {

using daemon::AcceptedState;
using daemon::RestoreReport;
using daemon::StateStore;
using nlohmann::json;

constexpr std::int64_t kNow = 1'800'000'000'000;  // a fixed wall clock (Unix ms)
constexpr std::int64_t kMaxCells = 1'000'000;

json file_doc() {
  return json::parse(R"({
    "environment": {"min": [0, 0, 0], "max": [5, 6, 4], "resolution": [10, 12, 8]},
    "model": {"sensing": "limited", "R": 4, "kappa": 3, "sigma": 1, "lambda": 2, "epsilon": 0.01},
    "density": {"base": 1, "gaussians": [{"mean": [1, 1, 0], "sigma": 0.5, "weight": 3}]},
    "cameras": [
      {"id": "a", "position": [0.2, 1, 3.8], "url": "http://127.0.0.1:9001/onvif/device_service",
       "calibration": {"mount": {"yaw_deg": 0},
                       "pan": {"native": [-1, 1], "angle_deg": [-170, 170]},
                       "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
                       "zoom": {"table": [[0, 30], [1, 3]]}}}]})");
}

// The state a previous run saved after the API moved camera a and added an event.
AcceptedState edited_state(const json& file) {
  AcceptedState s = daemon::accepted_from_file(file, kMaxCells);
  json cam = s.config.document()["cameras"][0];
  cam["position"][0] = 0.7;
  s.config.put_camera("a", cam);
  s.config_revision = 4;
  s.density.add_event({{"position", {2, 2, 0}}, {"sigma", 0.4}, {"weight", 2}, {"ttl_s", 60}},
                      kNow - 1000);
  s.density.add_event({{"position", {3, 3, 0}}, {"sigma", 0.4}, {"weight", 2}, {"ttl_s", 1}},
                      kNow - 5000);  // ended before kNow
  s.density_revision = 7;
  return s;
}

StateStore store_with(const std::string& name, const AcceptedState& s) {
  StateStore store(test::fresh_scratch_dir("accepted_state", name));
  store.save(daemon::kAcceptedDocument, daemon::accepted_record(s));
  return store;
}

bool noted(const RestoreReport& r, daemon::LogLevel level, const std::string& needle) {
  for (const auto& [l, text] : r.notes)
    if (l == level && text.find(needle) != std::string::npos) return true;
  return false;
}

TEST(AcceptedState, AnEmptyStateDirectoryStartsFromTheFile) {
  StateStore store(test::fresh_scratch_dir("accepted_state", "empty"));
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file_doc(), kMaxCells, kNow, report);
  EXPECT_FALSE(report.config_restored);
  EXPECT_FALSE(report.density_restored);
  EXPECT_TRUE(report.notes.empty());
  EXPECT_EQ(s.config_revision, 1);
  ASSERT_EQ(s.density.gaussians().size(), 1u);
  EXPECT_EQ(s.density.gaussians()[0].id, "g1");
  EXPECT_DOUBLE_EQ(s.config.config().cameras[0].calibration.position.x(), 0.2);
}

TEST(AcceptedState, ChangesMadeAgainstTheSameFileWinAndEndedEventsAreDropped) {
  const StateStore store = store_with("same", edited_state(file_doc()));
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file_doc(), kMaxCells, kNow, report);
  EXPECT_TRUE(report.config_restored);
  EXPECT_TRUE(report.density_restored);
  EXPECT_EQ(s.config_revision, 4);
  EXPECT_EQ(s.density_revision, 7);
  EXPECT_DOUBLE_EQ(s.config.config().cameras[0].calibration.position.x(), 0.7);
  ASSERT_EQ(s.density.events().size(), 1u);  // the one that ended is gone
  EXPECT_EQ(s.density.events()[0].ttl_s, 60.0);
  EXPECT_TRUE(noted(report, daemon::LogLevel::kInfo, "configuration restored (revision 4)"));
}

// An operator who edits the file means it: the file's part wins, each part on its own.
TEST(AcceptedState, AnEditedFileWinsOverTheChangesMadeAgainstItsOldContent) {
  const StateStore store = store_with("file-edited", edited_state(file_doc()));
  json file = file_doc();
  file["model"]["kappa"] = 5;  // the configuration part changed, the density did not
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file, kMaxCells, kNow, report);
  EXPECT_FALSE(report.config_restored);
  EXPECT_TRUE(report.density_restored);
  EXPECT_DOUBLE_EQ(s.config.config().cameras[0].calibration.position.x(), 0.2);
  EXPECT_DOUBLE_EQ(s.config.config().defaults.kappa, 5.0);
  EXPECT_EQ(s.density.events().size(), 1u);
  EXPECT_TRUE(noted(report, daemon::LogLevel::kWarning, "the config file changed"));
}

TEST(AcceptedState, AnUnusableSavedDocumentFallsBackToTheFileAndSaysSo) {
  const json file = file_doc();
  AcceptedState saved = daemon::accepted_from_file(file, kMaxCells);
  StateStore store(test::fresh_scratch_dir("accepted_state", "unusable"));
  json record = daemon::accepted_record(saved);
  record["config"]["config"]["cameras"][0]["position"] = {99, 0, 0};  // valid JSON, bad config
  record["density"]["density"] = "not a density";
  store.save(daemon::kAcceptedDocument, record);
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file, kMaxCells, kNow, report);
  EXPECT_FALSE(report.config_restored);
  EXPECT_FALSE(report.density_restored);
  EXPECT_TRUE(noted(report, daemon::LogLevel::kError, "saved configuration is unusable"));
  EXPECT_TRUE(noted(report, daemon::LogLevel::kError, "saved density is unusable"));
  EXPECT_EQ(s.density.gaussians().size(), 1u);
  // Both reasons count against --require-state; the one file behind them is kept aside once.
  EXPECT_EQ(report.unrestorable.size(), 2u);
  ASSERT_EQ(report.unusable_files.size(), 1u);
  EXPECT_EQ(report.unusable_files[0], store.dir() / "accepted.json");
}

// Both copies corrupt: nothing can be restored, and both files are named as evidence.
TEST(AcceptedState, CorruptCopiesAreUnrestorableAndNamed) {
  const StateStore store = store_with("corrupt", edited_state(file_doc()));
  std::ofstream(store.dir() / "accepted.json", std::ios::trunc) << "ptzcov-state 1 3 00\n{}\n";
  std::ofstream(store.dir() / "accepted.json.prev", std::ios::trunc) << "garbage";
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file_doc(), kMaxCells, kNow, report);
  EXPECT_FALSE(report.config_restored);
  EXPECT_FALSE(report.density_restored);
  EXPECT_EQ(s.config_revision, 1);
  ASSERT_EQ(report.unrestorable.size(), 1u);
  EXPECT_NE(report.unrestorable[0].find("accepted.json: "), std::string::npos);
  EXPECT_NE(report.unrestorable[0].find("accepted.json.prev: "), std::string::npos);
  EXPECT_EQ(report.unusable_files,
            (std::vector<std::filesystem::path>{store.dir() / "accepted.json",
                                                store.dir() / "accepted.json.prev"}));
}

// A corrupt current copy with a good backup is restored from the backup: not unrestorable, but
// the bad file is still kept aside (so the next save cannot make it the backup).
TEST(AcceptedState, ACorruptCurrentCopyIsRestoredFromTheBackup) {
  const AcceptedState edited = edited_state(file_doc());
  StateStore store = store_with("backup", edited);
  AcceptedState later = edited;
  later.config_revision = 5;
  store.save(daemon::kAcceptedDocument, daemon::accepted_record(later));
  std::ofstream(store.dir() / "accepted.json", std::ios::trunc) << "torn";
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file_doc(), kMaxCells, kNow, report);
  EXPECT_TRUE(report.config_restored);
  EXPECT_EQ(s.config_revision, 4);  // the backup holds the version before the last save
  EXPECT_TRUE(report.unrestorable.empty());
  EXPECT_EQ(report.unusable_files,
            (std::vector<std::filesystem::path>{store.dir() / "accepted.json"}));
  EXPECT_TRUE(noted(report, daemon::LogLevel::kError, "restored the previous copy"));
}

// State saved by a version that kept the two parts in two documents is still restored.
TEST(AcceptedState, TheOlderTwoDocumentFormIsRestored) {
  const AcceptedState edited = edited_state(file_doc());
  StateStore store(test::fresh_scratch_dir("accepted_state", "legacy"));
  store.save(daemon::kLegacyConfigDocument, daemon::config_record(edited));
  store.save(daemon::kLegacyDensityDocument, daemon::density_record(edited));
  RestoreReport report;
  const AcceptedState s = daemon::restore_accepted(store, file_doc(), kMaxCells, kNow, report);
  EXPECT_TRUE(report.config_restored);
  EXPECT_TRUE(report.density_restored);
  EXPECT_EQ(s.config_revision, 4);
  EXPECT_EQ(s.density_revision, 7);
}

TEST(AcceptedState, ABadFileIsRefusedWhateverTheStateHolds) {
  const StateStore store = store_with("bad-file", edited_state(file_doc()));
  json file = file_doc();
  file["cameras"][0]["url"] = "ftp://x";
  RestoreReport report;
  EXPECT_THROW(daemon::restore_accepted(store, file, kMaxCells, kNow, report), daemon::ConfigError);
}

}  // namespace
}  // namespace ptzcov
