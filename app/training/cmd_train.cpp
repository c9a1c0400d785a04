// `telenano train`: the training course (app/training, issue 15).
//   train list                                   the exercises, one JSON object
//   train run ID [--level L] [--operator ...] [--trainee NAME] [--db FILE] [--seed N] [-o attempt.csv]
//   train progress --trainee NAME [--db FILE]
//   train report --trainee NAME [--db FILE] -o report.html [--csv attempts.csv]
//   train benchmark [-o benchmarks.json]         the proficiency benchmarks from the expert model
#include <cmath>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/training/cmd_train.hpp"
#include "app/training/attempt.hpp"
#include "app/training/course.hpp"
#include "app/training/progress.hpp"
#include "app/training/report.hpp"
#include "app/training/scoring.hpp"
#include "app/training/training_db.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

namespace {

using namespace telenano::training;

const char* kUsage = "list | run ID [options] | progress --trainee NAME | report --trainee NAME -o report.html | benchmark";

std::string trainee_name(const Args& args, bool required) {
  const std::string name = args.str("--trainee");
  if (name.empty() && required) args.fail("--trainee NAME is required");
  for (char c : name)
    if (c == ',' || c == '\n' || c == '\r' || c == '"')
      args.fail("--trainee '" + name + "': a name may not contain commas, quotes or line breaks");
  if (name.size() > 100) args.fail("--trainee: at most 100 characters");
  return name;
}

std::string db_path(const Args& args) {
  const std::string p = args.str("--db");
  return p.empty() ? TrainingDb::default_path() : p;
}

int train_list(const Argv& argv) {
  Args args("telenano train list", "", "The course's exercises as one JSON object {\"exercises\": [...]}: id, title, "
                                        "skill, instructions,\npass criteria, proficiency and the levels.");
  if (!args.parse(argv)) return 0;
  std::cout << course_to_json(default_course()).dump() << "\n";
  return 0;
}

int train_run(const Argv& argv) {
  const Course& course = default_course();
  Args args("telenano train run",
            "ID [--level L] [--operator builtin:expert|builtin:novice|FILE.csv] [--trainee NAME] [--db FILE] "
            "[--seed N] [--guidance auto|on|off] [--answer K] [-o attempt.csv]",
            "One attempt at an exercise, headless, with the virtual linear-motor master and an operator: the\n"
            "models builtin:expert and builtin:novice (closed-loop on what they feel and see; docs/training.md)\n"
            "or a force script (CSV t_s,F_N). Prints one JSON object: exercise, level, trainee, passed, score\n"
            "(0-100), metrics, proficiency, damage events. With --trainee the attempt is recorded in the\n"
            "training database (--db, default $XDG_DATA_HOME/telenano/training.sqlite) and, without --level,\n"
            "runs at the trainee's open level with the guidance the progress gives (--guidance auto).\n"
            "Exercises: " + course.exercise_ids());
  args.positional("ID", "the exercise")
      .option("--level", "L", "level (default: the trainee's open level, else 1)")
      .option("--operator", "SPEC", "builtin:expert (default) | builtin:novice | FILE.csv of t_s,F_N")
      .option("--trainee", "NAME", "record the attempt for this trainee")
      .option("--db", "FILE", "training database (default $XDG_DATA_HOME/telenano/training.sqlite)")
      .option("--seed", "N", "seed of the noise and the operator model (default 1)")
      .option("--guidance", "MODE", "auto (fade with progress; off without --trainee) | on | off")
      .option("--answer", "K", "discriminate with a force script: the region named (1-based)")
      .output("FILE", "the attempt's trace, CSV (100 rows per second)");
  if (!args.parse(argv)) return 0;
  const Exercise& ex = course.exercise(args.positional_at(0));
  const std::string trainee = trainee_name(args, false);
  AttemptOptions opt;
  opt.operator_spec = args.str("--operator", "builtin:expert");
  opt.seed = std::uint64_t(args.integer("--seed", 1, 0, (1LL << 53)));
  opt.answer = int(args.integer("--answer", 0, 0, 6)) - 1;
  const std::string guidance = args.choice("--guidance", "auto", {"auto", "on", "off"});
  std::unique_ptr<TrainingDb> db;
  ExerciseProgress progress;
  if (!trainee.empty()) {
    db = std::make_unique<TrainingDb>(db_path(args));
    progress = exercise_progress(ex, db->attempts(trainee));
  }
  opt.level = int(args.integer("--level", trainee.empty() ? 1 : progress.level_reached, 1, 20));
  level_of(ex, opt.level);
  opt.guidance = guidance == "on" ? 1.0 : guidance == "off" || trainee.empty() ? 0.0
                 : attempt_guidance(progress, opt.level);
  const Attempt attempt = run_attempt(course, ex, opt);
  if (args.has("--output")) write_attempt_csv(args.str("--output"), attempt);
  json::Value out = attempt_to_json(ex, attempt, trainee);
  if (db) out["attempt_id"] = double(db->record(trainee, attempt, out["metrics"].dump()));
  std::cout << out.dump() << "\n";
  return 0;
}

int train_progress(const Argv& argv) {
  Args args("telenano train progress", "--trainee NAME [--db FILE]",
            "A trainee's record as one JSON object: the attempts and, per exercise, the level reached,\n"
            "whether proficient, the streak of passes and the guidance of the next attempt.");
  args.option("--trainee", "NAME", "the trainee").option("--db", "FILE", "training database");
  if (!args.parse(argv)) return 0;
  const std::string trainee = trainee_name(args, true);
  const TrainingDb db(db_path(args));
  const std::vector<AttemptRow> rows = db.attempts(trainee);
  std::cout << progress_to_json(trainee, course_progress(default_course(), rows), rows).dump() << "\n";
  return 0;
}

int train_report(const Argv& argv) {
  Args args("telenano train report", "--trainee NAME [--db FILE] -o report.html [--csv attempts.csv]",
            "The instructor's report: a self-contained HTML page (progress, learning curves as embedded PNG,\n"
            "the attempts, the tip-damage events); --csv also exports the attempts.");
  args.option("--trainee", "NAME", "the trainee")
      .option("--db", "FILE", "training database")
      .output("FILE", "the HTML page")
      .option("--csv", "FILE", "the attempts as CSV");
  if (!args.parse(argv)) return 0;
  const std::string trainee = trainee_name(args, true);
  if (!args.has("--output") && !args.has("--csv")) args.fail("-o report.html or --csv FILE is required");
  const TrainingDb db(db_path(args));
  const std::vector<AttemptRow> rows = db.attempts(trainee);
  if (args.has("--output")) write_report_html(args.str("--output"), default_course(), trainee, rows);
  if (args.has("--csv")) write_attempts_csv(args.str("--csv"), rows);
  json::Value out;
  out["trainee"] = trainee;
  out["attempts"] = int(rows.size());
  if (args.has("--output")) out["report"] = args.str("--output");
  if (args.has("--csv")) out["csv"] = args.str("--csv");
  std::cout << out.dump() << "\n";
  return 0;
}

// The proficiency benchmarks: the expert model at every level over seeds
// 1..kBenchmarkSeeds, the pass score kBenchmarkFraction of its mean score.
int train_benchmark(const Argv& argv) {
  Args args("telenano train benchmark", "[-o benchmarks.json]",
            "Runs the expert model on every exercise and level (five seeds) and writes the proficiency\n"
            "benchmarks (assets/training/benchmarks.json): the pass score is 80 % of the expert's mean.");
  args.output("FILE", "where to write (default: stdout)");
  if (!args.parse(argv)) return 0;
  const Course& course = default_course();
  json::Array list;
  for (const Exercise& ex : course.exercises)
    for (const ExerciseLevel& L : ex.levels) {
      double sum = 0, time = 0;
      int passes = 0;
      for (int seed = 1; seed <= kBenchmarkSeeds; ++seed) {
        AttemptOptions o;
        o.level = L.level;
        o.seed = std::uint64_t(seed);
        const Attempt a = run_attempt(course, ex, o);
        // The task criteria alone (the benchmark's own line aside).
        bool task = true;
        for (const std::string& f : a.failures) task = task && f.rfind("score ", 0) == 0;
        sum += a.score, time += a.metrics.time_s, passes += task;
      }
      json::Value b;
      b["exercise"] = ex.id;
      b["level"] = L.level;
      b["expert_mean_score"] = std::round(10 * sum / kBenchmarkSeeds) / 10;
      b["expert_mean_time_s"] = std::round(100 * time / kBenchmarkSeeds) / 100;
      b["expert_task_passes"] = passes;
      b["pass_score"] = std::floor(kBenchmarkFraction * sum / kBenchmarkSeeds);
      list.push_back(std::move(b));
    }
  json::Value doc;
  doc["_note"] = "written by `telenano train benchmark` (the expert model, seeds 1-5); pass_score = floor(0.8 x mean)";
  doc["benchmarks"] = std::move(list);
  if (args.has("--output")) {
    core::write_file_atomically(args.str("--output"), doc.dump_pretty() + "\n");
  } else {
    std::cout << doc.dump_pretty() << "\n";
  }
  return 0;
}

}  // namespace

int cmd_train(const Argv& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::cout << "usage: telenano train " << kUsage << "\n"
              << "The training course (docs/training.md): exercises, scored attempts, each trainee's record.\n"
              << "telenano train SUBCOMMAND --help for each.\n";
    return argv.empty() ? 2 : 0;
  }
  const Argv rest(argv.begin() + 1, argv.end());
  if (argv[0] == "list") return train_list(rest);
  if (argv[0] == "run") return train_run(rest);
  if (argv[0] == "progress") return train_progress(rest);
  if (argv[0] == "report") return train_report(rest);
  if (argv[0] == "benchmark") return train_benchmark(rest);
  throw InputError("unknown subcommand '" + argv[0] + "' (expected " + kUsage + ")");
}

}  // namespace telenano::app
