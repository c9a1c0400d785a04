#include "app/gui/mode_viewer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/edge/height_file.hpp"
#include "app/gui/script_actions.hpp"
#include "app/gui/style.hpp"
#include "app/vision/om_synthetic.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace fs = std::filesystem;

namespace {
const std::vector<std::string>& afm_extensions() {
  static const std::vector<std::string> e = {".gwy", ".gsf", ".txt", ".csv", ".png", ".tif", ".tiff", ".spm", ".sxm",
                                             ".nid", ".ibw", ".mi",  ".jpk", ".000", ".001", ".afm", ".stp", ".sdf"};
  return e;
}
const char* kLevels[] = {"none", "plane", "rows (median)"};
const char* kColormaps[] = {"gray", "gold", "uniform"};
}  // namespace

ViewerMode::ViewerMode(ModeHost& host) : host_(host), plot_profile_("profile", {"s", "m"}, {"z", "m"}) {
  plot_profile_.export_dir = host.out_dir();
}

std::string ViewerMode::open_file(const std::string& path) {
  try {
    core::AfmFile f = edge::load_height_file(path);
    if (f.channels.empty()) return path + ": no channels";
    file_ = std::move(f);
    file_.path = path;
    channel_ = 0;
    profile_m_.reset();
    if (!file_.warnings.empty()) host_.toast(file_.warnings.front(), true);
    show_channel();
    return "";
  } catch (const FileError& e) {
    return e.what();
  } catch (const InputError& e) {
    return e.what();
  }
}

void ViewerMode::enter() {
  active_ = true;
  show_channel();
}

void ViewerMode::leave() {
  active_ = false;
  host_.views().set_profile(std::nullopt);
}

void ViewerMode::pull() { host_.views().set_profile(profile_m_); }

void ViewerMode::show_channel() {
  if (file_.channels.empty() || !active_) return;
  channel_ = std::clamp(channel_, 0, int(file_.channels.size()) - 1);
  map_ = file_.channels[std::size_t(channel_)];
  if (level_ == Level::plane) core::level_plane(map_);
  if (level_ == Level::rows_median) core::level_rows_median(map_);
  vision::OmOptions om;
  om.cantilever = false;
  host_.views().set_map(map_, vision::synthesize_om_image(map_, {}, om));
}

void ViewerMode::controls() {
  UiProbe& probe = host_.probe();
  ImGui::PushFont(host_.fonts().large);
  ImGui::TextUnformatted("File viewer");
  ImGui::PopFont();
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("AFM files: .gwy .gsf .txt .png/.tif, vendor formats via Gwyddion");
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Open file...", {-1, 0})) {
    const fs::path start = file_.path.empty() ? fs::current_path() : fs::path(file_.path).parent_path();
    host_.browse(FileBrowser::Mode::open, "Open an AFM file", start, afm_extensions(), "",
                 [this](const fs::path& p) { return open_file(p.string()); });
  }
  probe.item("open_file");
  if (file_.channels.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("No file open. `telenano demo` writes out/demo-scan.gwy to try; `telenano gui FILE` opens one at start.");
    ImGui::PopTextWrapPos();
    return;
  }
  ImGui::TextWrapped("%s", fs::path(file_.path).filename().string().c_str());
  ImGui::TextDisabled("format %s, %zu channel(s)", file_.format.c_str(), file_.channels.size());
  // Channel and levelling.
  ImGui::TextDisabled("channel");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  const auto title = [&](int i) {
    const auto& c = file_.channels[std::size_t(i)];
    return std::to_string(i) + ": " + (c.title.empty() ? "untitled" : c.title) + " [" + c.z_unit + "]";
  };
  if (ImGui::BeginCombo("##channel", title(channel_).c_str())) {
    for (int i = 0; i < int(file_.channels.size()); ++i)
      if (ImGui::Selectable(title(i).c_str(), i == channel_)) channel_ = i, show_channel();
    ImGui::EndCombo();
  }
  ImGui::TextDisabled("level");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  int level = int(level_);
  if (ImGui::Combo("##level", &level, kLevels, 3)) level_ = Level(level), show_channel();
  ImGui::TextDisabled("colour");
  ImGui::SameLine(110);
  ViewPanel& views = host_.views();
  int cmap = int(views.view2d().colormap);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##colormap", &cmap, kColormaps, 3))
    views.edit_2d().colormap = views.edit_3d().colormap = render::Colormap(cmap);
  // What the map is.
  const core::HeightMap& m = map_;
  if (!m.empty()) {
    const auto [lo, hi] = std::minmax_element(m.data.begin(), m.data.end());
    ImGui::Separator();
    ImGui::Text("%d × %d px, %s × %s", m.xres, m.yres, core::format_si(m.xreal_m, "m").c_str(),
                core::format_si(m.yreal_m, "m").c_str());
    ImGui::Text("z: %s .. %s", core::format_si(*lo, m.z_unit).c_str(), core::format_si(*hi, m.z_unit).c_str());
  }
  // The vertical scaling α_z of Eq. 4.3, as the factor `--alpha-z` gives
  // (z_range = render::kDefaultZRange times it).
  float alpha_z = float(views.view3d().z_range / render::kDefaultZRange);
  ImGui::TextDisabled("α_z");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderFloat("##alpha_z", &alpha_z, 0.1f, 4.f, "×%.2f (Eq. 4.3)"))
    views.edit_3d().z_range = render::kDefaultZRange * alpha_z;
  host_.probe().item("alpha_z");
  ImGui::Separator();
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("Drag on the 2-D view to draw a profile; right-click the plot to export it.");
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Export channel...", {-1, 0})) {
    host_.browse(FileBrowser::Mode::save, "Export the channel", host_.out_dir(), {".gsf", ".gwy", ".txt", ".png", ".tif"},
                 fs::path(file_.path).stem().string() + "-ch" + std::to_string(channel_) + ".gsf",
                 [this](const fs::path& p) -> std::string {
                   try {
                     edge::save_height_file(map_, p.string());
                     host_.toast("exported " + p.string());
                     return "";
                   } catch (const std::exception& e) {
                     return e.what();
                   }
                 });
  }
  probe.item("export_channel");
}

void ViewerMode::views_input(const ViewInput2D& input) {
  if (input.drag_started && input.drag_m) profile_m_ = std::array<Eigen::Vector2d, 2>{*input.drag_m, *input.drag_m};
  else if (input.drag_m && profile_m_) (*profile_m_)[1] = *input.drag_m;
  if (input.drag_ended && profile_m_ && ((*profile_m_)[1] - (*profile_m_)[0]).norm() <= 0) profile_m_.reset();
}

void ViewerMode::plots(ImVec2 size) {
  const core::HeightMap& m = map_;
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w1 = std::floor((size.x - gap) * 0.64f);
  // The profile.
  PlotSeries profile{"profile", "z", colors::surface, {}, {}};
  if (profile_m_ && !m.empty()) {
    const auto& a = (*profile_m_)[0];
    const auto& b = (*profile_m_)[1];
    const int samples = std::clamp(int(std::max(m.xres, m.yres) * 1.5), 2, 4096);
    for (const auto& p : core::line_profile(m, a.x(), a.y(), b.x(), b.y(), samples)) {
      profile.x.push_back(p.s_m);
      profile.y.push_back(p.z);
    }
    profile.csv_name = "z_" + m.z_unit;
  }
  plot_profile_.set_labels(file_.channels.empty() ? "profile" : "profile of " + fs::path(file_.path).filename().string(),
                           {"s", "m"}, {"z", m.z_unit.empty() ? "m" : m.z_unit});
  plot_profile_.series = {profile};
  plot_profile_.draw("##profile", {w1, size.y});
  host_.probe().rect("plot_profile", plot_profile_.rect());
  host_.export_plot(plot_profile_);
  ImGui::SameLine();
  // The height distribution.
  Plot hist("height distribution", {"z", m.z_unit.empty() ? "m" : m.z_unit}, {"share", "%"});
  hist.export_dir = host_.out_dir();
  if (!m.empty()) {
    const auto [lo, hi] = std::minmax_element(m.data.begin(), m.data.end());
    constexpr int bins = 128;
    std::vector<double> counts(bins, 0), centres(bins);
    const double span = std::max(*hi - *lo, 1e-300);
    for (double z : m.data)
      if (std::isfinite(z)) counts[std::size_t(std::clamp(int((z - *lo) / span * bins), 0, bins - 1))] += 1;
    for (int i = 0; i < bins; ++i) centres[std::size_t(i)] = *lo + (i + 0.5) * span / bins, counts[std::size_t(i)] *= 100.0 / double(m.data.size());
    hist.series = {{"pixels", "share_percent", colors::extra, centres, counts}};
  }
  hist.draw("##hist", {size.x - w1 - gap, size.y});
  host_.export_plot(hist);
}

std::optional<std::string> ViewerMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name == "open") {
    const std::string why = open_file(args[0]);
    if (!why.empty()) return why;
    host_.switch_mode(ModeKind::viewer);
    return "";
  }
  if (name == "profile") {
    const core::HeightMap& m = host_.views().map_info();
    const auto at = [&](std::size_t i) {
      return Eigen::Vector2d(m.xoff_m + action_number(args, i) * m.xreal_m, m.yoff_m + action_number(args, i + 1) * m.yreal_m);
    };
    profile_m_ = std::array<Eigen::Vector2d, 2>{at(0), at(2)};
    return "";
  }
  return std::nullopt;
}

}  // namespace telenano::app::gui
