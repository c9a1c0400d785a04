// File viewer: open an AFM file with the browser, pick a channel, level it,
// draw a line profile on the 2-D view, export the channel or the profile.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::app::gui {

class ViewerMode final : public GuiMode {
 public:
  explicit ViewerMode(ModeHost& host);
  ModeKind kind() const override { return ModeKind::viewer; }
  void enter() override;
  void leave() override;
  void pull() override;
  void controls() override;
  void views_input(const ViewInput2D& input) override;
  void plots(ImVec2 size) override;
  ModeLayout layout() const override { return {"2-D  (drag: profile)"}; }
  // open FILE (and switch to the viewer), profile FX0 FY0 FX1 FY1
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;

  // "" or why the file could not be opened.
  std::string open_file(const std::string& path);

 private:
  enum class Level { none, plane, rows_median };
  void show_channel();

  ModeHost& host_;
  bool active_ = false;
  core::AfmFile file_;
  int channel_ = 0;
  Level level_ = Level::none;
  core::HeightMap map_;  // the channel as levelled
  std::optional<std::array<Eigen::Vector2d, 2>> profile_m_;
  Plot plot_profile_;
};

}  // namespace telenano::app::gui
