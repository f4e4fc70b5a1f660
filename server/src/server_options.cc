#include "server_options.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

namespace vantage::server {

Status ValidateServerOptions(const ServerOptions& options) {
  if (options.listen.find(':') == std::string::npos) {
    return Status::InvalidArgument("listen must be HOST:PORT, got '" + options.listen + "'");
  }
  if (options.max_sessions < 1) return Status::InvalidArgument("max-sessions must be >= 1");
  if (!(options.session_ttl_s >= 0) || !std::isfinite(options.session_ttl_s)) {
    return Status::InvalidArgument("session-ttl must be >= 0 seconds");
  }
  if (options.max_message_mb < 1 || options.max_message_mb > 2047) {
    return Status::InvalidArgument("max-message-mb must be in [1, 2047]");
  }
  if (options.threads < 0 || options.threads > 1024) {
    return Status::InvalidArgument("threads must be in [0, 1024]");
  }
  if (spdlog::level::from_str(options.log_level) == spdlog::level::off &&
      options.log_level != "off") {
    return Status::InvalidArgument(
        "log-level must be one of: trace, debug, info, warning, error, critical, off; got '" +
        options.log_level + "'");
  }
  if (!(options.grace_period_s >= 0) || !std::isfinite(options.grace_period_s)) {
    return Status::InvalidArgument("grace-period must be >= 0 seconds");
  }
  if (options.max_points < 1) return Status::InvalidArgument("max-points must be >= 1");
  return Status::Ok();
}

Status LoadServerOptionsYaml(const std::string& path, ServerOptions* options) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    return Status::InvalidArgument("config file " + path + ": " + error.what());
  }
  if (root.IsNull()) return Status::Ok();
  if (!root.IsMap()) return Status::InvalidArgument("config file " + path + " must be a mapping");
  for (const auto& entry : root) {
    std::string key = entry.first.as<std::string>();
    std::replace(key.begin(), key.end(), '_', '-');
    const YAML::Node& value = entry.second;
    try {
      if (key == "listen") {
        options->listen = value.as<std::string>();
      } else if (key == "max-sessions") {
        options->max_sessions = value.as<std::size_t>();
      } else if (key == "session-ttl") {
        options->session_ttl_s = value.as<double>();
      } else if (key == "max-message-mb") {
        options->max_message_mb = value.as<int>();
      } else if (key == "threads") {
        options->threads = value.as<int>();
      } else if (key == "log-level") {
        options->log_level = value.as<std::string>();
      } else if (key == "grace-period") {
        options->grace_period_s = value.as<double>();
      } else if (key == "max-points") {
        options->max_points = value.as<std::size_t>();
      } else if (key == "engine") {
        StatusOr<EngineKind> engine = EngineKindFromName(value.as<std::string>());
        if (!engine.ok())
          return Status::InvalidArgument("config file " + path + ": " + engine.status().message());
        options->engine = *engine;
      } else {
        return Status::InvalidArgument(
            "config file " + path + ": unknown key '" + key +
            "'; known: listen, max-sessions, session-ttl, max-message-mb, threads, log-level, "
            "grace-period, max-points, engine");
      }
    } catch (const YAML::Exception&) {
      return Status::InvalidArgument("config file " + path + ": key '" + key +
                                     "' has a value of the wrong type");
    }
  }
  return ValidateServerOptions(*options);
}

}  // namespace vantage::server
