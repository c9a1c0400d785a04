// Pieces that the modes' control panels share (tele-touch, surface tactile):
// the panel's heading and the master widget's view of the loop's latest row.
#pragma once

#include "app/gui/app.hpp"
#include "app/gui/master_widget.hpp"
#include "app/gui/style.hpp"

namespace telenano::app::gui {

// The mode's title in the large font, the thesis section it follows in grey,
// and one wrapped line on what to do.
void mode_heading(const Fonts& fonts, const char* title, const char* section, const char* what_to_do);

// The master as the latest row of `history` left it (at rest when empty),
// with the arm's half travel from `setup` when there is one. The finger's
// cursor is left at 0 for the caller to place.
MasterView latest_master_view(const SignalHistory& history, const TrainingSetup* setup);

}  // namespace telenano::app::gui
