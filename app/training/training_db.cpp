#include "app/training/training_db.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "physics/core/error.hpp"
#include "physics/core/utc_time.hpp"

namespace telenano::training {

namespace {

// The schema, one step per version: step k takes version k-1 to k.
//  1: trainees and attempts;
//  2: whether guidance was on (attempts.guidance) and the damage events.
const char* const kMigrations[] = {
    "CREATE TABLE trainees(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, created_utc TEXT NOT NULL);"
    "CREATE TABLE attempts(id INTEGER PRIMARY KEY, trainee_id INTEGER NOT NULL REFERENCES trainees(id),"
    " exercise TEXT NOT NULL, level INTEGER NOT NULL, started_utc TEXT NOT NULL, operator TEXT NOT NULL,"
    " seed INTEGER NOT NULL, passed INTEGER NOT NULL, score REAL NOT NULL, pass_score REAL NOT NULL,"
    " time_s REAL, peak_force_N REAL, tip_damage_events INTEGER NOT NULL, position_error_m REAL,"
    " path_length_m REAL, normalized_jerk REAL, metrics_json TEXT NOT NULL);"
    "CREATE INDEX attempts_by_trainee ON attempts(trainee_id, exercise, id);",
    "ALTER TABLE attempts ADD COLUMN guidance REAL NOT NULL DEFAULT 0;"
    "CREATE TABLE damage_events(id INTEGER PRIMARY KEY, attempt_id INTEGER NOT NULL REFERENCES attempts(id),"
    " t_s REAL NOT NULL, kind TEXT NOT NULL, load_N REAL, lateral_N REAL, peak_ratio REAL,"
    " radius_before_m REAL, radius_after_m REAL);"
    "CREATE INDEX damage_by_attempt ON damage_events(attempt_id);",
};
static_assert(std::size(kMigrations) == TrainingDb::kSchemaVersion);

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why + "; the file is left as it is (give another --db)");
}

// A statement with its bindings; finalized when it goes.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw InputError(path + ": database error: " + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
  Statement& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(s_, i, v)); }
  Statement& bind(int i, const std::string& v) { return check(sqlite3_bind_text(s_, i, v.c_str(), -1, SQLITE_TRANSIENT)); }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError(path_ + ": database error: " + sqlite3_errmsg(db_));
  }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(s_, c); }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) throw InputError(path_ + ": database error: " + sqlite3_errmsg(db_));
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string path_;
};

std::int64_t pragma_int(sqlite3* db, const char* sql, const std::string& path) {
  Statement s(db, sql, path);
  return s.step() ? s.integer(0) : 0;
}

// Before anything writes: is this file ours (or empty)?
void verify_existing(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) refuse(path, "cannot be read (" + ec.message() + ")");
  if (size == 0) return;  // an empty file: SQLite takes it as a new database
  char header[16] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(header, sizeof header);
  if (!in || std::memcmp(header, "SQLite format 3\0", 16) != 0)
    refuse(path, "not a telenano training database (not an SQLite file)");
  // Reads only (a read-only connection cannot open a WAL database whose
  // -shm is gone, as ours are between sessions): nothing below writes.
  sqlite3* ro = nullptr;
  if (sqlite3_open_v2(path.c_str(), &ro, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string why = ro ? sqlite3_errmsg(ro) : "cannot open";
    sqlite3_close(ro);
    refuse(path, "cannot be opened as a database (" + why + ")");
  }
  sqlite3_busy_timeout(ro, TrainingDb::kBusyTimeout_ms);
  std::string problem;
  try {
    const std::int64_t app = pragma_int(ro, "PRAGMA application_id", path);
    const std::int64_t version = pragma_int(ro, "PRAGMA user_version", path);
    const std::int64_t tables = pragma_int(ro, "SELECT count(*) FROM sqlite_master", path);
    if (app != TrainingDb::kApplicationId && !(app == 0 && version == 0 && tables == 0))
      problem = "an SQLite database of another application, not a telenano training database";
    else if (version > TrainingDb::kSchemaVersion)
      problem = "a training database of a newer telenano (schema " + std::to_string(version) + ", this one knows " +
                std::to_string(TrainingDb::kSchemaVersion) + ")";
    else {
      Statement check(ro, "PRAGMA quick_check", path);
      if (!check.step() || check.text(0) != "ok") problem = "damaged (SQLite quick_check: " + check.text(0) + ")";
    }
  } catch (const InputError& e) {
    const std::string what = e.what();
    problem = "damaged (" + what.substr(what.find("database error: ") == std::string::npos ? 0 : what.find("database error: ") + 16) + ")";
  }
  sqlite3_close(ro);
  if (!problem.empty()) refuse(path, problem);
}

}  // namespace

std::string TrainingDb::default_path() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  std::filesystem::path base;
  if (xdg && *xdg && std::filesystem::path(xdg).is_absolute())
    base = xdg;
  else {
    const char* home = std::getenv("HOME");
    if (!home || !*home) throw InputError("no --db given and neither XDG_DATA_HOME nor HOME is set");
    base = std::filesystem::path(home) / ".local" / "share";
  }
  return (base / "telenano" / "training.sqlite").string();
}

TrainingDb::TrainingDb(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!fs::is_regular_file(path, ec)) refuse(path, "not a regular file");
    verify_existing(path);
  } else if (fs::path(path).has_parent_path()) {
    fs::create_directories(fs::path(path).parent_path(), ec);
    if (ec) throw InputError(path + ": cannot create its folder (" + ec.message() + ")");
  }
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path + ": cannot open the training database (" + why + ")");
  }
  sqlite3_busy_timeout(db_, kBusyTimeout_ms);
  try {
    // One writer sets the schema up or migrates it; the others wait, then
    // find it done. The journal goes to WAL once the file is ours.
    exec("BEGIN IMMEDIATE");
    const std::int64_t app = pragma_int(db_, "PRAGMA application_id", path_);
    const int version = int(pragma_int(db_, "PRAGMA user_version", path_));
    const std::int64_t tables = pragma_int(db_, "SELECT count(*) FROM sqlite_master", path_);
    if (app != kApplicationId && !(app == 0 && version == 0 && tables == 0)) {
      exec("ROLLBACK");
      refuse(path_, "an SQLite database of another application, not a telenano training database");
    }
    if (version < kSchemaVersion) migrate(version);
    exec("COMMIT");
    Statement wal(db_, "PRAGMA journal_mode=WAL", path_);
    wal.step();
    exec("PRAGMA foreign_keys=ON");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

TrainingDb::~TrainingDb() { sqlite3_close(db_); }

void TrainingDb::exec(const char* sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw InputError(path_ + ": database error: " + why);
  }
}

void TrainingDb::migrate(int from) {
  for (int v = from; v < kSchemaVersion; ++v) exec(kMigrations[v]);
  exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
  exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
}

std::int64_t TrainingDb::record(const std::string& trainee, const Attempt& a, const std::string& metrics_json) {
  if (trainee.empty()) throw InputError("a trainee name is needed to record an attempt");
  // The busy timeout waits for other writers; a writer that still finds the
  // database locked tries again, so that no attempt is lost.
  for (int attempt = 0;; ++attempt) {
    try {
      exec("BEGIN IMMEDIATE");
      {
        Statement add(db_, "INSERT OR IGNORE INTO trainees(name, created_utc) VALUES(?, ?)", path_);
        add.bind(1, trainee).bind(2, core::utc_now()).step();
      }
      std::int64_t trainee_id = 0;
      {
        Statement q(db_, "SELECT id FROM trainees WHERE name = ?", path_);
        q.bind(1, trainee);
        if (q.step()) trainee_id = q.integer(0);
      }
      Statement ins(db_,
                    "INSERT INTO attempts(trainee_id, exercise, level, started_utc, operator, seed, passed, score, "
                    "pass_score, time_s, peak_force_N, tip_damage_events, position_error_m, path_length_m, "
                    "normalized_jerk, metrics_json, guidance) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                    path_);
      const auto& m = a.metrics;
      ins.bind(1, trainee_id).bind(2, a.exercise).bind(3, std::int64_t(a.level)).bind(4, core::utc_now());
      ins.bind(5, a.operator_name).bind(6, std::int64_t(a.seed)).bind(7, std::int64_t(a.passed)).bind(8, a.score);
      ins.bind(9, a.pass_score).bind(10, m.time_s).bind(11, m.peak_force_N).bind(12, std::int64_t(m.tip_damage_events));
      ins.bind(13, std::isfinite(m.position_error_m) ? m.position_error_m : -1.0).bind(14, m.path_length_m);
      ins.bind(15, m.normalized_jerk).bind(16, metrics_json).bind(17, a.guidance);
      ins.step();
      const std::int64_t id = sqlite3_last_insert_rowid(db_);
      for (const DamageEvent& d : a.damage) {
        Statement e(db_,
                    "INSERT INTO damage_events(attempt_id, t_s, kind, load_N, lateral_N, peak_ratio, radius_before_m, "
                    "radius_after_m) VALUES(?,?,?,?,?,?,?,?)",
                    path_);
        e.bind(1, id).bind(2, d.t_s).bind(3, d.kind).bind(4, d.load_N).bind(5, d.lateral_N).bind(6, d.peak_ratio);
        e.bind(7, d.radius_before_m).bind(8, d.radius_after_m).step();
      }
      exec("COMMIT");
      return id;
    } catch (const InputError&) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      const int code = sqlite3_errcode(db_);
      if ((code != SQLITE_BUSY && code != SQLITE_LOCKED) || attempt >= 20) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(50 * (attempt + 1)));
    }
  }
}

std::vector<AttemptRow> TrainingDb::attempts(const std::string& trainee) const {
  std::vector<AttemptRow> rows;
  Statement q(db_,
              "SELECT a.id, t.name, a.exercise, a.level, a.started_utc, a.operator, a.seed, a.guidance, a.passed, "
              "a.score, a.pass_score, a.time_s, a.peak_force_N, a.tip_damage_events, a.position_error_m, "
              "a.path_length_m, a.normalized_jerk, a.metrics_json FROM attempts a JOIN trainees t ON t.id = a.trainee_id "
              "WHERE t.name = ? ORDER BY a.id",
              path_);
  q.bind(1, trainee);
  while (q.step()) {
    AttemptRow r;
    r.id = q.integer(0), r.trainee = q.text(1), r.exercise = q.text(2), r.level = int(q.integer(3));
    r.started_utc = q.text(4), r.operator_name = q.text(5), r.seed = std::uint64_t(q.integer(6));
    r.guidance = q.real(7), r.passed = q.integer(8) != 0, r.score = q.real(9), r.pass_score = q.real(10);
    r.time_s = q.real(11), r.peak_force_N = q.real(12), r.tip_damage_events = int(q.integer(13));
    r.position_error_m = q.real(14), r.path_length_m = q.real(15), r.normalized_jerk = q.real(16);
    r.metrics_json = q.text(17);
    rows.push_back(std::move(r));
  }
  Statement d(db_,
              "SELECT e.attempt_id, e.t_s, e.kind, e.load_N, e.lateral_N, e.peak_ratio, e.radius_before_m, "
              "e.radius_after_m FROM damage_events e JOIN attempts a ON a.id = e.attempt_id JOIN trainees t ON "
              "t.id = a.trainee_id WHERE t.name = ? ORDER BY e.id",
              path_);
  d.bind(1, trainee);
  while (d.step()) {
    DamageEvent e;
    const std::int64_t id = d.integer(0);
    e.t_s = d.real(1), e.kind = d.text(2), e.load_N = d.real(3), e.lateral_N = d.real(4), e.peak_ratio = d.real(5);
    e.radius_before_m = d.real(6), e.radius_after_m = d.real(7);
    for (AttemptRow& r : rows)
      if (r.id == id) r.damage.push_back(e);
  }
  return rows;
}

std::vector<std::string> TrainingDb::trainees() const {
  std::vector<std::string> names;
  Statement q(db_, "SELECT name FROM trainees ORDER BY name", path_);
  while (q.step()) names.push_back(q.text(0));
  return names;
}

}  // namespace telenano::training
