// The instructor's report of one trainee (issue 15): a self-contained HTML page
// (no outside file: the learning curves are the project's own PNG plots,
// app/edge/line_plot.hpp, embedded as data: URIs), with the progress per
// exercise, every attempt and every tip-damage event; and the attempts as
// CSV (columns named with their units).
#pragma once

#include <string>
#include <vector>

#include "app/training/course.hpp"
#include "app/training/training_db.hpp"

namespace telenano::training {

// Writes the page; FileError when it cannot be written.
void write_report_html(const std::string& path, const Course& course, const std::string& trainee,
                       const std::vector<AttemptRow>& attempts);

std::string attempts_csv_header();
void write_attempts_csv(const std::string& path, const std::vector<AttemptRow>& attempts);

// RFC 4648 base64 (the data: URIs).
std::string base64(const std::string& bytes);

}  // namespace telenano::training
