// The trainee record (app/training/training_db.hpp) as users meet it through
// `telenano train`: concurrent writers, refused files left byte for byte as
// they were, the schema migration, the report and the CSV export.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "app/training/training_db.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
using telenano::test_cli::FolderTest;
using telenano::test_cli::Result;
using telenano::test_cli::slurp;

class TrainDb : public FolderTest {
 protected:
  // A refused database: exit 2, one line naming the file, and not a byte changed.
  void expect_refused_unchanged(const std::filesystem::path& file, const std::string& needle) {
    const std::string before = slurp(file);
    const std::string name = file.filename().string();
    for (const std::string& cmd :
         {"train progress --trainee ann --db " + name, "train run approach --trainee ann --db " + name}) {
      const auto r = run(cmd);
      test_cli::expect_one_line_refusal(r, cmd, needle);
      EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    }
    EXPECT_EQ(slurp(file), before) << name << " was changed";
    EXPECT_FALSE(std::filesystem::exists(file.string() + "-wal"));
  }
};

// Six `train run` processes for two trainees at once on one database, each
// an attempt of ~0.3 s of computing after ~1 s of start-up: their
// transactions overlap, and every attempt must be there afterwards.
TEST_F(TrainDb, ConcurrentWritersLoseNoAttempt) {
  const auto start = std::chrono::steady_clock::now();
  std::string line;
  for (int i = 0; i < 6; ++i)
    line += test_cli::shell_quote(TELENANO_BINARY) + " train run approach --seed " + std::to_string(i + 1) +
            " --trainee " + (i % 2 ? "ann" : "bob") + " --db class.sqlite >run" + std::to_string(i) + ".json 2>&1 & ";
  const auto r = test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && { " + line + "wait; }");
  EXPECT_EQ(r.status, 0) << r.err;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<double> ids;
  for (int i = 0; i < 6; ++i) {
    const std::string out = slurp(dir_ / ("run" + std::to_string(i) + ".json"));
    const json::Value v = json::parse(out, "run" + std::to_string(i));
    ASSERT_TRUE(v.find("attempt_id")) << out;
    ids.push_back(v.find("attempt_id")->as_number());
  }
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::unique(ids.begin(), ids.end()), ids.end());
  training::TrainingDb db((dir_ / "class.sqlite").string());
  EXPECT_EQ(db.attempts("ann").size(), 3u);
  EXPECT_EQ(db.attempts("bob").size(), 3u);
  EXPECT_EQ(db.trainees(), (std::vector<std::string>{"ann", "bob"}));
  const auto p = run("train progress --trainee ann --db class.sqlite");
  ASSERT_EQ(p.status, 0) << p.err;
  const json::Value v = json::parse(p.out);
  EXPECT_EQ(v.find("attempts")->as_array().size(), 3u);
  RecordProperty("six_writers_wall_s", std::to_string(wall_s));
}


TEST_F(TrainDb, RefusesForeignAndDamagedFilesWithoutTouchingThem) {
  std::ofstream(dir_ / "notes.sqlite") << "these are my notes, not a database\n";
  expect_refused_unchanged(dir_ / "notes.sqlite", "not an SQLite file");
  // Another application's database.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir_ / "other.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE recipes(name TEXT); INSERT INTO recipes VALUES('bread');", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  expect_refused_unchanged(dir_ / "other.sqlite", "another application");
  // One of ours with its pages damaged: record one attempt, then scribble
  // over the middle of the file (the schema and data pages).
  ASSERT_EQ(run("train run approach --trainee ann --db ours.sqlite").status, 0);
  { training::TrainingDb flush((dir_ / "ours.sqlite").string()); }  // checkpointed on close
  std::string bytes = slurp(dir_ / "ours.sqlite");
  ASSERT_GT(bytes.size(), 4096u);
  for (std::size_t i = 100; i < bytes.size(); i += 7) bytes[i] = char(0xA5);
  std::ofstream(dir_ / "ours.sqlite", std::ios::binary) << bytes;
  expect_refused_unchanged(dir_ / "ours.sqlite", "damaged");
}

// A schema-1 file (before guidance and damage events were kept) is migrated
// in place: its attempt stays, the new columns get their defaults.
TEST_F(TrainDb, MigratesTheFirstSchema) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir_ / "v1.sqlite").c_str(), &db), SQLITE_OK);
  const std::string v1 =
      "CREATE TABLE trainees(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, created_utc TEXT NOT NULL);"
      "CREATE TABLE attempts(id INTEGER PRIMARY KEY, trainee_id INTEGER NOT NULL REFERENCES trainees(id),"
      " exercise TEXT NOT NULL, level INTEGER NOT NULL, started_utc TEXT NOT NULL, operator TEXT NOT NULL,"
      " seed INTEGER NOT NULL, passed INTEGER NOT NULL, score REAL NOT NULL, pass_score REAL NOT NULL,"
      " time_s REAL, peak_force_N REAL, tip_damage_events INTEGER NOT NULL, position_error_m REAL,"
      " path_length_m REAL, normalized_jerk REAL, metrics_json TEXT NOT NULL);"
      "CREATE INDEX attempts_by_trainee ON attempts(trainee_id, exercise, id);"
      "INSERT INTO trainees VALUES(1, 'cleo', '2024-01-01T00:00:00Z');"
      "INSERT INTO attempts VALUES(1, 1, 'touch', 1, '2024-01-01T00:00:01Z', 'builtin:expert', 1, 1, 60, 44,"
      " 12, 1.5e-7, 0, -1, 0.006, 3e5, '{}');"
      "PRAGMA application_id=1414419538; PRAGMA user_version=1;";
  ASSERT_EQ(sqlite3_exec(db, v1.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  ASSERT_EQ(1414419538, training::TrainingDb::kApplicationId);
  {
    training::TrainingDb opened((dir_ / "v1.sqlite").string());
    const auto rows = opened.attempts("cleo");
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].exercise, "touch");
    EXPECT_EQ(rows[0].score, 60);
    EXPECT_EQ(rows[0].guidance, 0);
    EXPECT_TRUE(rows[0].damage.empty());
  }
  ASSERT_EQ(sqlite3_open((dir_ / "v1.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), training::TrainingDb::kSchemaVersion);
  sqlite3_finalize(s);
  sqlite3_close(db);
}

// The record's pictures and exports: a novice's damaged touch and an
// expert's pass, then the report (self-contained: its learning curves are
// PNG data URIs) and the CSV with a header of named columns.
TEST_F(TrainDb, ReportAndCsvOfATrainee) {
  ASSERT_EQ(run("train run touch --operator builtin:novice --trainee dan --db r.sqlite").status, 0);
  ASSERT_EQ(run("train run touch --trainee dan --db r.sqlite -o attempt.csv").status, 0);
  const auto r = run("train report --trainee dan --db r.sqlite -o report.html --csv attempts.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = slurp(dir_ / "report.html");
  EXPECT_NE(html.find("<img alt=\"learning curve: touch\" src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_NE(html.find("Tip-damage events"), std::string::npos);
  EXPECT_NE(html.find("&rarr;"), std::string::npos);  // the novice's blunted tip
  const std::string csv = slurp(dir_ / "attempts.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "id,started_utc,trainee,exercise,level,operator,seed,guidance,passed,score,"
                                           "pass_score,time_s,peak_force_N,tip_damage_events,position_error_m,"
                                           "path_length_m,normalized_jerk");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const std::string trace = slurp(dir_ / "attempt.csv");
  EXPECT_EQ(trace.rfind("t_s,master_x_m,hand_F_N,felt_F_N", 0), 0u);
  // The progress of the touch exercise: two attempts, one passed.
  const json::Value p = json::parse(run("train progress --trainee dan --db r.sqlite").out);
  const json::Value& touch = p.find("exercises")->as_array()[1];
  EXPECT_EQ(touch.find("exercise")->as_string(), "touch");
  EXPECT_EQ(touch.find("attempts")->as_number(), 2);
  EXPECT_EQ(touch.find("consecutive_passes")->as_number(), 1);
  EXPECT_FALSE(touch.find("proficient")->as_bool());
}

TEST_F(TrainDb, CommandLineRefusals) {
  expect_refused("train run nosuch", "unknown exercise 'nosuch'");
  expect_refused("train run touch --level 9", "has levels 1 to 3");
  expect_refused("train run touch --operator builtin:wizard", "unknown operator model");
  expect_refused("train progress --db x.sqlite", "--trainee NAME is required");
  expect_refused("train run touch --trainee a,b --db x.sqlite", "may not contain commas");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.sqlite"));
}

// Without --db the record goes to $XDG_DATA_HOME/telenano/training.sqlite.
TEST_F(TrainDb, DefaultsToTheXdgDataHome) {
  env_ = "XDG_DATA_HOME=" + test_cli::shell_quote((dir_ / "xdg").string());
  ASSERT_EQ(run("train run approach --trainee eve").status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "xdg" / "telenano" / "training.sqlite"));
}
