// vantage-server's options, declared once in a table (name, value, default, help, check): the
// command line, the YAML reader and the README's table all follow from it.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "vantage/status.h"
#include "vantage/visibility.h"

namespace vantage::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // HOST:PORT; port 0 picks a free one
  std::size_t max_sessions = 64;
  double session_ttl_s = 3600;  // idle sessions are evicted after this; 0 never
  int max_message_mb = 64;      // largest request or response
  int threads = 0;              // worker threads; 0: one per core
  std::string log_level = "info";
  double grace_period_s = 5;           // on SIGTERM/SIGINT, in-flight calls get this long
  std::size_t max_points = 5'000'000;  // per scan
  // Memory: every session together (0: three quarters of the machine's), one session (0: no
  // limit of its own); rays that update beyond the workspace are cut to max_ray_m.
  std::size_t max_memory_mb = 0;
  std::size_t max_session_mb = 4096;
  double max_ray_m = 20;
  std::size_t max_plan_rays = std::size_t(1) << 28;  // candidates x rays a plan may trace
  EngineKind engine = EngineKind::kFast;             // for requests that leave it unspecified
  // Durable sessions: empty keeps state in memory only.
  std::string state_dir;
  std::string fsync = "always";        // always, interval or never
  std::string journal_codec = "none";  // none or zstd
  std::size_t compact_records = 8;     // a snapshot after this many scans in a journal
  std::size_t compact_mb = 256;        // or this many MiB of journal
  bool keep_evicted = false;           // evicted sessions' files go to DIR/evicted/
  // Security: TLS with a certificate and key (PEM); client certificates required and verified
  // against a CA (mTLS); tenants and their token hashes. All empty: plaintext, no auth.
  std::string tls_cert;
  std::string tls_key;
  std::string tls_client_ca;
  std::string auth_file;
  // Prometheus metrics over HTTP (with TLS when tls_cert is set): empty: none.
  std::string metrics_listen;
  // The browser view on that listener: its files (empty: found beside the binary), and whether,
  // without an auth file, hosts other than loopback may read the sessions through it.
  std::string viewer_dir;
  bool viewer_remote = false;
};

// One option: `--name VALUE` on the command line, `name: VALUE` (or name_with_underscores) in YAML.
struct ServerOption {
  std::string name;
  std::string value_name;  // "N", "HOST:PORT", ...
  std::string help;
  // The option's value as text (the defaults, for the help and the README).
  std::function<std::string(const ServerOptions&)> get;
  // Parses and checks `text` into the options; invalid_argument naming the option.
  std::function<Status(const std::string& text, ServerOptions*)> set;
  // Checks the option's value in `options` (set does too).
  std::function<Status(const ServerOptions& options)> check;
};

// Every option, in the order of the help.
const std::vector<ServerOption>& ServerOptionTable();

// Every option's check.
Status ValidateServerOptions(const ServerOptions& options);

// Reads a YAML mapping of option names over `options`. Unknown keys and bad values are
// invalid_argument naming the file and the key.
Status LoadServerOptionsYaml(const std::string& path, ServerOptions* options);
// The same from the file's text (`path` names it in messages).
Status ParseServerOptionsYaml(const std::string& text, const std::string& path,
                              ServerOptions* options);

// The flags that are not options of a running server (the command line's own).
struct CommandLineFlag {
  std::string name;
  std::string value_name;  // empty: a switch
  std::string help;
};
const std::vector<CommandLineFlag>& CommandLineOnlyFlags();

// The README's table of the options and flags: flag, default, meaning.
std::string ServerOptionsMarkdown();

}  // namespace vantage::server
