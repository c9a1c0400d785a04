#include "haptics/link/observer_client.hpp"

#include "haptics/link/height_map_message.hpp"
#include "physics/core/error.hpp"

namespace telenano::link {

ObserverClient::ObserverClient(const HostPort& server, const Key& key, double timeout_s) {
  connection_ = connect_to_server(server, key, Role::observer, timeout_s);
  udp_ = std::make_unique<UdpSocket>(HostPort{is_loopback_host(server.host) ? "127.0.0.1" : "0.0.0.0", 0});
  receiver_ = std::make_unique<DatagramReceiver>(connection_.keys.slave_to_master, connection_.session);
  json::Value request;
  request["udp_port"] = udp_->port();
  const std::string where = server.host + ":" + std::to_string(server.port);
  if (!connection_.channel->send_json(MessageType::observe, request))
    throw InputError(where + ": the observe request could not be sent");
  MessageType type{};
  try {
    if (!connection_.channel->receive_json(type, welcome_, timeout_s + 2))
      throw InputError("the slave closed the connection (a wrong key?)");
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  if (type != MessageType::observe_ok) {
    const json::Value* why = welcome_.find("error");
    throw InputError(where + ": the slave refused the observer: " +
                     (why && why->is_string() ? why->as_string() : std::string("no reason given")));
  }
}

bool ObserverClient::poll(double wait_s) {
  bool fresh = false;
  if (wait_s > 0) udp_->wait(wait_s);
  std::uint8_t buffer[kMaxDatagramBytes + 1];
  for (int i = 0; i < 4096; ++i) {
    const long k = udp_->receive(buffer, sizeof buffer, nullptr);
    if (k < 0) break;
    Received r;
    if (receiver_->receive(buffer, static_cast<std::size_t>(std::min<long>(k, long(sizeof buffer))), r) &&
        r.header.type == DatagramType::observer_frame) {
      frame_ = r.frame;
      ++frames_;
      fresh = true;
    }
  }
  return fresh;
}

core::HeightMap ObserverClient::sample_image() {
  json::Value r;
  r["what"] = "sample";
  if (!connection_.channel->send_json(MessageType::image_request, r)) throw InputError("observer: the request failed");
  MessageType type{};
  std::string body;
  if (!connection_.channel->receive(type, body, 30)) throw InputError("observer: no image came");
  if (type != MessageType::image) throw InputError("observer: the slave has no sample image");
  return decode_height_map(body);
}

json::Value ObserverClient::try_command(const std::string& kind) {
  json::Value c;
  c["kind"] = kind;
  json::Value answer;
  MessageType type{};
  if (!connection_.channel->send_json(MessageType::command, c) || !connection_.channel->receive_json(type, answer, 3))
    throw InputError("observer: no answer to the command");
  return answer;
}

haptics::TeleopRecord observer_record(const ObserverFrame& f, double z0_m) {
  haptics::TeleopRecord r{};
  r.t_s = f.t_s;
  r.master_x_m = f.master_x_m;
  r.master_F_N = f.master_F_N;
  r.slave_x_m = f.z_m - z0_m;
  r.slave_F_N = f.force_N;
  r.alpha_p_master_x_m = f.alpha_p * f.master_x_m;
  r.alpha_f_slave_F_N = f.alpha_f * f.force_N;
  r.fault = f.faults;
  r.master_x_ref_m = f.master_x_m;
  r.gap_m = f.gap_m;
  r.deflection_V = f.deflection_V;
  r.surface_height_m = f.surface_height_m;
  r.tip_x_m = f.tip_x_m;
  r.tip_y_m = f.tip_y_m;
  r.stage_z_m = f.z_m - z0_m;
  r.contact = (f.flags & kSlaveFlagContact) != 0;
  r.link_delay_s = f.rtt_s > 0 ? f.rtt_s / 2 : 0.0;
  return r;
}

}  // namespace telenano::link
