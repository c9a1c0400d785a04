#include "app/training/report.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/edge/line_plot.hpp"
#include "app/training/progress.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"

namespace telenano::training {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fmt(double x, int digits = 3) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

// The learning curve of one exercise: score per attempt, the pass score,
// passes and failures marked; as PNG bytes.
std::string curve_png(const Exercise& ex, const std::vector<AttemptRow>& rows, const std::string& scratch) {
  edge::PlotSeries score{{}, {}, "score", 0x1f77b4}, passed{{}, {}, "passed", 0x2ca02c}, failed{{}, {}, "failed", 0xd62728},
      bench{{}, {}, "pass score", 0x7f7f7f}, guidance{{}, {}, "guidance x100", 0xff7f0e};
  passed.points = failed.points = true;
  bench.dashed = guidance.dashed = true;
  int n = 0;
  for (const AttemptRow& r : rows) {
    if (r.exercise != ex.id) continue;
    ++n;
    score.x.push_back(n), score.y.push_back(r.score);
    (r.passed ? passed : failed).x.push_back(n);
    (r.passed ? passed : failed).y.push_back(r.score);
    bench.x.push_back(n), bench.y.push_back(r.pass_score);
    guidance.x.push_back(n), guidance.y.push_back(100 * r.guidance);
  }
  if (n == 0) return "";
  edge::write_plot_png(scratch, {{"", "attempt", "score", {score, bench, guidance, passed, failed}}}, 640, 240);
  std::ifstream in(scratch, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  std::error_code ec;
  std::filesystem::remove(scratch, ec);
  return bytes.str();
}

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned b0 = static_cast<unsigned char>(bytes[i]);
    const unsigned b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const unsigned b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const unsigned v = (b0 << 16) | (b1 << 8) | b2;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

void write_report_html(const std::string& path, const Course& course, const std::string& trainee,
                       const std::vector<AttemptRow>& rows) {
  const std::vector<ExerciseProgress> progress = course_progress(course, rows);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>telenano training report: "
    << escape(trainee) << "</title>\n<style>body{font-family:sans-serif;margin:2em;color:#222}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;font-size:90%}"
       "th{background:#eee}.pass{color:#1a7f37}.fail{color:#b42318}.damage{background:#fde8e8}"
       "img{display:block;margin:0.5em 0}</style></head><body>\n";
  h << "<h1>Training report: " << escape(trainee) << "</h1>\n<p>" << rows.size() << " attempts in "
    << escape(course.name) << " (course version " << course.version << ").</p>\n";
  h << "<h2>Progress</h2>\n<table><tr><th>exercise</th><th>attempts</th><th>level reached</th><th>proficient at</th>"
       "<th>streak</th><th>best score</th><th>tip damage</th><th>guidance next</th></tr>\n";
  for (const ExerciseProgress& p : progress) {
    std::string levels;
    for (int l : p.proficient_levels) levels += (levels.empty() ? "" : ", ") + std::to_string(l);
    h << "<tr><td>" << escape(p.exercise) << "</td><td>" << p.attempts << "</td><td>" << p.level_reached << "</td><td>"
      << (levels.empty() ? "-" : levels) << "</td><td>" << p.streak << " / " << p.passes_needed << "</td><td>"
      << fmt(p.best_score) << "</td><td>" << p.damage_events << "</td><td>" << fmt(p.guidance, 2) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Learning curves</h2>\n";
  const std::string scratch = (std::filesystem::temp_directory_path() /
                               ("telenano-report-" + std::to_string(::getpid()) + ".png")).string();
  for (const Exercise& ex : course.exercises) {
    const std::string png = curve_png(ex, rows, scratch);
    if (png.empty()) continue;
    h << "<h3>" << escape(ex.title) << " (" << escape(ex.id) << ")</h3>\n";
    h << "<img alt=\"learning curve: " << escape(ex.id) << "\" src=\"data:image/png;base64," << base64(png) << "\">\n";
  }
  h << "<h2>Attempts</h2>\n<table><tr><th>#</th><th>when (UTC)</th><th>exercise</th><th>level</th><th>operator</th>"
       "<th>guidance</th><th>score</th><th>pass score</th><th>result</th><th>time [s]</th><th>peak force [nN]</th>"
       "<th>position error [nm]</th><th>path [mm]</th><th>normalised jerk</th><th>tip damage</th></tr>\n";
  for (const AttemptRow& r : rows)
    h << "<tr" << (r.tip_damage_events ? " class=\"damage\"" : "") << "><td>" << r.id << "</td><td>"
      << escape(r.started_utc) << "</td><td>" << escape(r.exercise) << "</td><td>" << r.level << "</td><td>"
      << escape(r.operator_name) << "</td><td>" << fmt(r.guidance, 2) << "</td><td>" << fmt(r.score) << "</td><td>"
      << fmt(r.pass_score) << "</td><td class=\"" << (r.passed ? "pass\">passed" : "fail\">failed") << "</td><td>"
      << fmt(r.time_s) << "</td><td>" << fmt(r.peak_force_N * 1e9) << "</td><td>"
      << (r.position_error_m >= 0 ? fmt(r.position_error_m * 1e9) : "-") << "</td><td>" << fmt(r.path_length_m * 1e3)
      << "</td><td>" << fmt(r.normalized_jerk) << "</td><td>" << r.tip_damage_events << "</td></tr>\n";
  h << "</table>\n<h2>Tip-damage events</h2>\n";
  int events = 0;
  std::ostringstream d;
  for (const AttemptRow& r : rows)
    for (const DamageEvent& e : r.damage) {
      ++events;
      d << "<tr><td>" << r.id << "</td><td>" << escape(r.exercise) << "</td><td>" << fmt(e.t_s) << "</td><td>"
        << escape(e.kind) << "</td><td>" << fmt(e.load_N * 1e9) << "</td><td>" << fmt(e.peak_ratio) << "</td><td>"
        << fmt(e.radius_before_m * 1e9) << " &rarr; " << fmt(e.radius_after_m * 1e9) << "</td></tr>\n";
    }
  if (events == 0)
    h << "<p>None.</p>\n";
  else
    h << "<table><tr><th>attempt</th><th>exercise</th><th>t [s]</th><th>kind</th><th>load [nN]</th>"
         "<th>stress / limit</th><th>tip radius [nm]</th></tr>\n"
      << d.str() << "</table>\n";
  h << "<p>Scores, criteria and the models: docs/training.md.</p>\n</body></html>\n";
  core::write_file_atomically(path, h.str());  // whole or not at all (docs/files.md)
}

std::string attempts_csv_header() {
  return "id,started_utc,trainee,exercise,level,operator,seed,guidance,passed,score,pass_score,time_s,peak_force_N,"
         "tip_damage_events,position_error_m,path_length_m,normalized_jerk";
}

void write_attempts_csv(const std::string& path, const std::vector<AttemptRow>& rows) {
  core::OutputFile file(path);  // whole or not at all (docs/files.md)
  std::ostream& out = file.stream();
  out << attempts_csv_header() << '\n';
  auto n = [](double x) { return json::format_number(x); };
  for (const AttemptRow& r : rows)
    out << r.id << ',' << r.started_utc << ',' << r.trainee << ',' << r.exercise << ',' << r.level << ','
        << r.operator_name << ',' << r.seed << ',' << n(r.guidance) << ',' << (r.passed ? 1 : 0) << ',' << n(r.score)
        << ',' << n(r.pass_score) << ',' << n(r.time_s) << ',' << n(r.peak_force_N) << ',' << r.tip_damage_events << ','
        << (r.position_error_m >= 0 ? n(r.position_error_m) : "") << ',' << n(r.path_length_m) << ','
        << n(r.normalized_jerk) << '\n';
  file.commit();
}

}  // namespace telenano::training
