#include "app/gui/slave_chooser.hpp"

#include <imgui.h>

#include <cstdio>
#include <cstring>
#include <iterator>

namespace telenano::app::gui {

namespace {
// The kinds, as the chooser lists them: the label, the --slave prefix, and
// what the address field holds (null: no address).
struct Kind {
  const char* label;
  const char* prefix;
  const char* address_hint;
};
constexpr Kind kKinds[] = {
    {"Nano Simulator (in process)", "sim", nullptr},
    {"simulated DAQ rig (comedi:sim)", "comedi:sim", nullptr},
    {"DAQ rig file (comedi:RIG.json)", "comedi:", "RIG.json"},
    {"Nanonis controller (nanonis://)", "nanonis://", "HOST:PORT"},
    {"telenano slave-serve (net://)", "net://", "HOST:PORT"},
};
}  // namespace

void SlaveChooser::take(const std::string& text) {
  shown_ = text;
  kind_ = 0;
  address_[0] = 0;
  // A kind without an address by its whole text first (comedi:sim is not a rig file named "sim").
  for (int k = 0; k < int(std::size(kKinds)); ++k)
    if (!kKinds[k].address_hint && text == kKinds[k].prefix) {
      kind_ = k;
      return;
    }
  for (int k = 0; k < int(std::size(kKinds)); ++k) {
    const std::string prefix = kKinds[k].prefix;
    if (kKinds[k].address_hint && text.rfind(prefix, 0) == 0) {
      kind_ = k;
      std::snprintf(address_, sizeof address_, "%s", text.substr(prefix.size()).c_str());
      return;
    }
  }
}

void SlaveChooser::draw(SessionHost& session, UiProbe& probe) {
  if (session.slave_text() != shown_) take(session.slave_text());
  ImGui::SetNextItemWidth(-1);
  ImGui::Combo("##slave_kind", &kind_, [](void*, int i, const char** out) { return (*out = kKinds[i].label), true; },
               nullptr, int(std::size(kKinds)));
  probe.item("slave_kind");
  const Kind& kind = kKinds[kind_];
  if (kind.address_hint) {
    ImGui::SetNextItemWidth(-1);
    ImGui::InputTextWithHint("##slave_address", kind.address_hint, address_, sizeof address_);
    probe.item("slave_address");
  }
  const std::string text = std::string(kind.prefix) + (kind.address_hint ? address_ : "");
  if (ImGui::Button("Connect")) {
    shown_ = text;
    session.connect(text);
  }
  probe.item("slave_connect");
  ImGui::SameLine();
  if (ImGui::Button("Disconnect")) session.disconnect();
  probe.item("slave_disconnect");
  // One line: what the session drives, or why not.
  ImGui::PushTextWrapPos(0);
  if (session.held())
    ImGui::TextDisabled("the calibration wizard uses %s (no session runs here)", session.slave_text().c_str());
  else if (session.opening())
    ImGui::TextDisabled("%s", session.opening_text().c_str());
  else if (session.disconnected())
    ImGui::TextDisabled("disconnected: no session runs (Connect starts one)");
  else if (!session.error().empty())
    ImGui::TextColored({1.f, 0.45f, 0.35f, 1.f}, "no session: %s", session.error().c_str());
  else if (session.live())
    ImGui::TextDisabled("driving %s", session.slave_text().c_str());
  ImGui::PopTextWrapPos();
  probe.item("slave_line");
}

}  // namespace telenano::app::gui
