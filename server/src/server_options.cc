#include "server_options.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "state/state_store.h"

namespace vantage::server {
namespace {

std::string Text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A whole-string number of type T.
template <typename T>
bool ParseNumber(const std::string& text, T* value) {
  const char* end = text.data() + text.size();
  const auto [last, error] = std::from_chars(text.data(), end, *value);
  return error == std::errc() && last == end;
}

template <typename T>
ServerOption Number(std::string name, std::string value_name, std::string help,
                    T ServerOptions::*field, T min, T max, std::string range_text) {
  ServerOption option;
  option.name = name;
  option.value_name = std::move(value_name);
  option.help = std::move(help);
  option.get = [field](const ServerOptions& options) {
    if constexpr (std::is_integral_v<T>) {
      return std::to_string(options.*field);
    } else {
      return Text(options.*field);
    }
  };
  option.check = [name, field, min, max, range_text](const ServerOptions& options) {
    const T value = options.*field;
    if (!(value >= min && value <= max)) {  // NaN fails too
      return Status::InvalidArgument(name + " must be " + range_text + ", got " +
                                     Text(double(value)));
    }
    return Status::Ok();
  };
  option.set = [name, field, range_text, check = option.check](const std::string& text,
                                                               ServerOptions* options) {
    T value{};
    if (!ParseNumber(text, &value)) {
      return Status::InvalidArgument(name + " must be " + range_text + ", got '" + text + "'");
    }
    ServerOptions trial = *options;
    trial.*field = value;
    VANTAGE_RETURN_IF_ERROR(check(trial));
    *options = trial;
    return Status::Ok();
  };
  return option;
}

// A text option, checked as a whole.
ServerOption TextOption(std::string name, std::string value_name, std::string help,
                        std::string ServerOptions::*field,
                        std::function<Status(const ServerOptions&)> check) {
  ServerOption option;
  option.name = std::move(name);
  option.value_name = std::move(value_name);
  option.help = std::move(help);
  option.get = [field](const ServerOptions& options) { return options.*field; };
  option.set = [field, check](const std::string& text, ServerOptions* options) {
    ServerOptions trial = *options;
    trial.*field = text;
    VANTAGE_RETURN_IF_ERROR(check(trial));
    *options = trial;
    return Status::Ok();
  };
  option.check = std::move(check);
  return option;
}

// A switch: true or false (also 1 or 0).
ServerOption Bool(std::string name, std::string help, bool ServerOptions::*field) {
  ServerOption option;
  option.name = name;
  option.value_name = "BOOL";
  option.help = std::move(help);
  option.get = [field](const ServerOptions& o) { return std::string(o.*field ? "true" : "false"); };
  option.set = [name, field](const std::string& text, ServerOptions* o) {
    if (text == "true" || text == "1") {
      o->*field = true;
    } else if (text == "false" || text == "0") {
      o->*field = false;
    } else {
      return Status::InvalidArgument(name + " must be true or false, got '" + text + "'");
    }
    return Status::Ok();
  };
  option.check = [](const ServerOptions&) { return Status::Ok(); };
  return option;
}

ServerOption Choice(std::string name, std::string value_name, std::string help,
                    std::function<std::string(const ServerOptions&)> get,
                    std::function<Status(const std::string&, ServerOptions*)> set,
                    std::function<Status(const ServerOptions&)> check) {
  return ServerOption{std::move(name), std::move(value_name), std::move(help),
                      std::move(get),  std::move(set),        std::move(check)};
}

Status CheckListen(const ServerOptions& options) {
  if (options.listen.find(':') == std::string::npos) {
    return Status::InvalidArgument("listen must be HOST:PORT, got '" + options.listen + "'");
  }
  return Status::Ok();
}

Status CheckMetricsListen(const ServerOptions& options) {
  const std::string& listen = options.metrics_listen;
  if (listen.empty()) return Status::Ok();
  const std::size_t colon = listen.rfind(':');
  const std::string port = colon == std::string::npos ? "" : listen.substr(colon + 1);
  if (colon == 0 || port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    return Status::InvalidArgument("metrics-listen must be HOST:PORT, got '" + listen + "'");
  }
  return Status::Ok();
}

bool IsLogLevel(const std::string& level) {
  return level == "off" || spdlog::level::from_str(level) != spdlog::level::off;
}

Status CheckLogLevel(const ServerOptions& options) {
  if (!IsLogLevel(options.log_level)) {
    return Status::InvalidArgument(
        "log-level must be one of: trace, debug, info, warning, error, critical, off; got '" +
        options.log_level + "'");
  }
  return Status::Ok();
}

std::vector<ServerOption> MakeTable() {
  constexpr double kInf = 1e300;
  std::vector<ServerOption> table;
  table.push_back(TextOption(
      "listen", "HOST:PORT",
      "where to listen; port 0 picks a free port (the first line on stdout, `vantage-server "
      "listening on HOST:PORT`, names it)",
      &ServerOptions::listen, CheckListen));
  table.push_back(Number<std::size_t>(
      "max-sessions", "N", "live sessions at most; more is `RESOURCE_EXHAUSTED`",
      &ServerOptions::max_sessions, 1, 1'000'000, "in [1, 1000000]"));
  table.push_back(Number<double>(
      "session-ttl", "S", "idle sessions are evicted after S seconds (with a log line); 0 never",
      &ServerOptions::session_ttl_s, 0.0, kInf, ">= 0 seconds"));
  table.push_back(Number<int>("max-message-mb", "N", "largest request or response (MiB)",
                              &ServerOptions::max_message_mb, 1, 2047, "in [1, 2047]"));
  table.push_back(Number<std::size_t>("max-points", "N", "points per scan at most",
                                      &ServerOptions::max_points, 1, std::size_t(1) << 40, ">= 1"));
  table.push_back(Number<std::size_t>(
      "max-memory-mb", "N",
      "memory budget of all sessions together (their octrees, sensor rays, and what a scan could "
      "add, reserved before it runs); past it CreateSession, ImportModel and IntegrateScan are "
      "`RESOURCE_EXHAUSTED`; 0 is three quarters of the machine's memory",
      &ServerOptions::max_memory_mb, 0, std::size_t(1) << 40, ">= 0"));
  table.push_back(Number<std::size_t>(
      "max-session-mb", "N", "memory one session may hold, the same way; 0 no limit of its own",
      &ServerOptions::max_session_mb, 0, std::size_t(1) << 40, ">= 0"));
  table.push_back(Number<double>(
      "max-ray-m", "M",
      "rays of scans that update everywhere (not only the workspace) are cut to M metres",
      &ServerOptions::max_ray_m, 0.01, 1e6, "in [0.01, 1e6] metres"));
  table.push_back(Number<std::size_t>(
      "max-plan-rays", "N",
      "rays a PlanViews or EvaluateViews may trace (feasible candidates x the sensor's rays, both "
      "passes of a two-pass plan); "
      "more is `RESOURCE_EXHAUSTED` before any is traced, and ListMethods reports it; 0 no cap",
      &ServerOptions::max_plan_rays, 0, std::size_t(1) << 50, ">= 0"));
  table.push_back(Number<int>("threads", "N",
                              "worker threads for the RPCs and planning; 0 is one per core",
                              &ServerOptions::threads, 0, 1024, "in [0, 1024]"));
  table.push_back(Choice(
      "engine", "NAME",
      "visibility engine for requests that leave it unspecified: `fast`, or `reference` "
      "(OctoMap's own ray keys and a tree search per voxel)",
      [](const ServerOptions& o) { return std::string(EngineKindName(o.engine)); },
      [](const std::string& text, ServerOptions* o) {
        StatusOr<EngineKind> engine = EngineKindFromName(text);
        if (!engine.ok()) return engine.status();
        o->engine = *engine;
        return Status::Ok();
      },
      [](const ServerOptions&) { return Status::Ok(); }));
  table.push_back(Number<double>(
      "grace-period", "S",
      "on SIGTERM/SIGINT, health turns NOT_SERVING and in-flight calls get S seconds",
      &ServerOptions::grace_period_s, 0.0, kInf, ">= 0 seconds"));
  table.push_back(TextOption("log-level", "L", "trace, debug, info, warning, error, critical, off",
                             &ServerOptions::log_level, CheckLogLevel));
  table.push_back(TextOption(
      "state-dir", "DIR",
      "keep every session in DIR (its configuration, snapshots and a journal of its scans), so "
      "that a restart brings them back; empty: in memory only",
      &ServerOptions::state_dir, [](const ServerOptions&) { return Status::Ok(); }));
  table.push_back(TextOption(
      "fsync", "POLICY",
      "`always`: a scan is on disk before it is acknowledged; `interval`: journals are flushed "
      "every second; `never`: when the kernel writes them",
      &ServerOptions::fsync,
      [](const ServerOptions& o) { return FsyncPolicyFromName(o.fsync).status(); }));
  table.push_back(
      TextOption("journal-codec", "NAME", "`none` or `zstd`: how journal records are stored",
                 &ServerOptions::journal_codec, [](const ServerOptions& o) {
                   if (o.journal_codec == "none" || o.journal_codec == "zstd") return Status::Ok();
                   return Status::InvalidArgument("journal-codec must be none or zstd, got '" +
                                                  o.journal_codec + "'");
                 }));
  table.push_back(Number<std::size_t>(
      "compact-records", "N", "a session's snapshot is rewritten after N journaled scans",
      &ServerOptions::compact_records, 1, 1'000'000, "in [1, 1000000]"));
  table.push_back(Number<std::size_t>("compact-mb", "N", "or after N MiB of journal",
                                      &ServerOptions::compact_mb, 1, 1'000'000, "in [1, 1000000]"));
  table.push_back(Bool("keep-evicted",
                       "keep the files of idle sessions that are evicted (in DIR/evicted/)",
                       &ServerOptions::keep_evicted));
  const auto no_check = [](const ServerOptions&) { return Status::Ok(); };
  table.push_back(TextOption("tls-cert", "FILE",
                             "serve TLS with this certificate chain (PEM); needs `--tls-key`",
                             &ServerOptions::tls_cert, no_check));
  table.push_back(TextOption("tls-key", "FILE", "the private key of `--tls-cert` (PEM)",
                             &ServerOptions::tls_key, no_check));
  table.push_back(TextOption(
      "tls-client-ca", "FILE",
      "require client certificates signed by this CA (PEM) and verify them (mTLS); needs "
      "`--tls-cert`",
      &ServerOptions::tls_client_ca, no_check));
  table.push_back(TextOption(
      "auth-file", "FILE",
      "tenants and the SHA-256 of their bearer tokens (YAML; see Security): every call then needs "
      "`authorization: Bearer <token>`, and a session is its tenant's alone; empty: no auth",
      &ServerOptions::auth_file, no_check));
  table.push_back(TextOption(
      "metrics-listen", "HOST:PORT",
      "serve Prometheus metrics at http://HOST:PORT/metrics (https with tls-cert; with an "
      "auth-file an admin tenant's bearer token is needed); the second line on stdout, "
      "`vantage-server metrics on HOST:PORT`, names the port; empty: none",
      &ServerOptions::metrics_listen, CheckMetricsListen));
  table.push_back(TextOption(
      "viewer-dir", "DIR",
      "the browser view's files (index.html, viewer.js, three.min.js) that the metrics listener "
      "serves at /; empty: beside the binary (viewer/) or installed (../share/vantage/viewer)",
      &ServerOptions::viewer_dir, no_check));
  table.push_back(Bool("viewer-remote",
                       "without an auth-file, let hosts other than loopback read the sessions "
                       "through the viewer's API (with one, tokens decide)",
                       &ServerOptions::viewer_remote));
  return table;
}

}  // namespace

const std::vector<ServerOption>& ServerOptionTable() {
  static const std::vector<ServerOption> table = MakeTable();
  return table;
}

Status ValidateServerOptions(const ServerOptions& options) {
  for (const ServerOption& option : ServerOptionTable()) {
    VANTAGE_RETURN_IF_ERROR(option.check(options));
  }
  // Checks of several options together, once all are set.
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return Status::InvalidArgument("tls-cert and tls-key go together: give both or neither");
  }
  if (!options.tls_client_ca.empty() && options.tls_cert.empty()) {
    return Status::InvalidArgument("tls-client-ca needs tls-cert and tls-key (mTLS is TLS)");
  }
  return Status::Ok();
}

Status LoadServerOptionsYaml(const std::string& path, ServerOptions* options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument("config file " + path + ": could not be opened");
  std::stringstream text;
  text << in.rdbuf();
  return ParseServerOptionsYaml(text.str(), path, options);
}

Status ParseServerOptionsYaml(const std::string& text, const std::string& path,
                              ServerOptions* options) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    return Status::InvalidArgument("config file " + path + ": " + error.what());
  }
  if (root.IsNull()) return Status::Ok();
  if (!root.IsMap()) return Status::InvalidArgument("config file " + path + " must be a mapping");
  const std::vector<ServerOption>& table = ServerOptionTable();
  for (const auto& entry : root) {
    std::string key;
    try {
      key = entry.first.as<std::string>();
    } catch (const YAML::Exception&) {
      return Status::InvalidArgument("config file " + path + ": a key is not a string");
    }
    std::replace(key.begin(), key.end(), '_', '-');
    const auto option = std::find_if(table.begin(), table.end(),
                                     [&](const ServerOption& o) { return o.name == key; });
    if (option == table.end()) {
      std::string known;
      for (const ServerOption& o : table) known += (known.empty() ? "" : ", ") + o.name;
      return Status::InvalidArgument("config file " + path + ": unknown key '" + key +
                                     "'; known: " + known);
    }
    if (!entry.second.IsScalar()) {
      return Status::InvalidArgument("config file " + path + ": key '" + key +
                                     "' must have a single value");
    }
    const Status set = option->set(entry.second.Scalar(), options);
    if (!set.ok()) {
      return Status::InvalidArgument("config file " + path + ": " + set.message());
    }
  }
  return ValidateServerOptions(*options);
}

const std::vector<CommandLineFlag>& CommandLineOnlyFlags() {
  static const std::vector<CommandLineFlag> flags = {
      {"config", "FILE",
       "a YAML mapping with the same keys (`max-sessions: 8` or `max_sessions: 8`); flags given "
       "on the command line win"},
      {"probe", "HOST:PORT",
       "asks the server there for its gRPC health and exits 0 only for SERVING (the container's "
       "health check); over TLS with `--tls-ca`, and with `--tls-cert`/`--tls-key` as its client "
       "certificate for an mTLS server"},
      {"tls-ca", "FILE", "with `--probe`: the CA (PEM) that signed the server's certificate"},
      {"options-markdown", "", "prints this table and exits"},
  };
  return flags;
}

std::string ServerOptionsMarkdown() {
  const ServerOptions defaults;
  std::string table = "| flag | default | meaning |\n| --- | --- | --- |\n";
  for (const ServerOption& option : ServerOptionTable()) {
    const std::string value = option.get(defaults);
    table += "| `--" + option.name + " " + option.value_name + "` | " +
             (value.empty() ? std::string() : "`" + value + "`") + " | " + option.help + " |\n";
  }
  for (const CommandLineFlag& flag : CommandLineOnlyFlags()) {
    table += "| `--" + flag.name + (flag.value_name.empty() ? "" : " " + flag.value_name) +
             "` | | " + flag.help + " |\n";
  }
  return table;
}

}  // namespace vantage::server
