// `telenano bench detect`: the particle detectors of the OM panel on the
// synthetic view (app/vision/accuracy.hpp): error against the true centre
// and time per detection, per method, imaging condition and radius.
#include "app/bench/bench.hpp"
#include "app/vision/accuracy.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::app {

namespace {
// A row per method, condition and radius, in its key order.
const json::Fields<vision::DetectorAccuracy> kRowFields = {TELENANO_JSON_MEMBERS(
    vision::DetectorAccuracy, method, condition, radius_m, found, mean_error_px, rms_error_px, max_error_px,
    ms_per_detection)};
}  // namespace

json::Value bench_detect(const BenchOptions& options) {
  const int trials = options.quick ? 4 : 40;
  json::Value out;
  out["trials"] = trials;
  out["rows"] = json::array(vision::measure_detector_accuracy(trials, 1, 0.5), kRowFields);
  return out;
}

}  // namespace telenano::app
