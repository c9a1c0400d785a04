// What the modes' control panels share: the panel's heading.
#pragma once

#include "app/gui/style.hpp"

namespace telenano::app::gui {

// The mode's title in the large font, the thesis section it follows in grey,
// and one wrapped line on what to do.
void mode_heading(const Fonts& fonts, const char* title, const char* section, const char* what_to_do);

}  // namespace telenano::app::gui
