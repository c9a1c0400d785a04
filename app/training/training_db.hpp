// Each trainee's record (issue 15): an embedded SQLite database (Debian's
// libsqlite3), by default $XDG_DATA_HOME/telenano/training.sqlite
// (~/.local/share when XDG_DATA_HOME is unset). docs/training.md "Database".
//
//  - The file is ours when its SQLite header is there, its application_id is
//    kApplicationId ("TNTR") and its user_version (the schema version) is one
//    we know; an older version is migrated in one transaction, a newer one,
//    a foreign database, a damaged file (quick_check) or any other file is
//    refused with one line and never written: the checks run on a read-only
//    connection before the file is opened for writing.
//  - WAL journal and a busy timeout: several processes (a class on one
//    machine, scripts) record at once; each attempt is one IMMEDIATE
//    transaction, retried while the database is busy, so none is lost.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/training/attempt.hpp"

struct sqlite3;

namespace telenano::training {

// One recorded attempt, as read back.
struct AttemptRow {
  std::int64_t id = 0;
  std::string trainee, exercise, started_utc, operator_name;
  int level = 1;
  std::uint64_t seed = 0;
  double guidance = 0;
  bool passed = false;
  double score = 0, pass_score = 0;
  double time_s = 0, peak_force_N = 0, position_error_m = 0, path_length_m = 0, normalized_jerk = 0;
  int tip_damage_events = 0;
  std::string metrics_json;               // every metric, as train run printed it
  std::vector<DamageEvent> damage;
};

class TrainingDb {
 public:
  static constexpr std::int32_t kApplicationId = 0x544E5452;  // "TNTR"
  static constexpr int kSchemaVersion = 2;
  static constexpr int kBusyTimeout_ms = 15000;

  // Opens (creating it and its folder when absent) or refuses: InputError
  // with one line naming the file and why.
  explicit TrainingDb(const std::string& path);
  ~TrainingDb();
  TrainingDb(const TrainingDb&) = delete;
  TrainingDb& operator=(const TrainingDb&) = delete;

  // Records an attempt of `trainee` (created on first use); returns its id.
  std::int64_t record(const std::string& trainee, const Attempt& attempt, const std::string& metrics_json);
  // Every attempt of a trainee, oldest first (with their damage events).
  std::vector<AttemptRow> attempts(const std::string& trainee) const;
  std::vector<std::string> trainees() const;
  const std::string& path() const { return path_; }

  // $XDG_DATA_HOME/telenano/training.sqlite, or ~/.local/share/...
  static std::string default_path();

 private:
  void exec(const char* sql) const;
  void migrate(int from_version);
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace telenano::training
