// `telenano bench detect`: the particle detectors of the OM panel on the
// synthetic view (app/vision/accuracy.hpp): error against the true centre
// and time per detection, per method, imaging condition and radius.
#include "app/bench/bench.hpp"
#include "app/vision/accuracy.hpp"

namespace telenano::app {

json::Value bench_detect(const BenchOptions& options) {
  const int trials = options.quick ? 4 : 40;
  json::Value out;
  out["trials"] = trials;
  json::Array rows;
  for (const vision::DetectorAccuracy& a : vision::measure_detector_accuracy(trials, 1, 0.5)) {
    json::Value r;
    r["method"] = a.method;
    r["condition"] = a.condition;
    r["radius_m"] = a.radius_m;
    r["found"] = a.found;
    r["mean_error_px"] = a.mean_error_px;
    r["rms_error_px"] = a.rms_error_px;
    r["max_error_px"] = a.max_error_px;
    r["ms_per_detection"] = a.ms_per_detection;
    rows.push_back(r);
  }
  out["rows"] = rows;
  return out;
}

}  // namespace telenano::app
