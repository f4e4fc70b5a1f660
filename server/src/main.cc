// vantage-server: the next-best-view planning service.
#include <grpcpp/generic/generic_stub.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <future>
#include <iostream>

#include "server.h"

namespace {

// --probe: asks the server at `address` for its overall health (grpc.health.v1.Health/Check
// with an empty request) and exits 0 only for SERVING: the container's HEALTHCHECK.
int Probe(const std::string& address) {
  grpc::GenericStub stub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
  grpc::Slice empty;
  const grpc::ByteBuffer request(&empty, 1);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status status) { done.set_value(std::move(status)); });
  const grpc::Status status = done.get_future().get();
  if (!status.ok()) {
    std::cerr << "vantage-server --probe: " << address << ": " << status.error_message() << "\n";
    return 1;
  }
  grpc::Slice body;
  (void)response.DumpToSingleSlice(&body);
  // HealthCheckResponse{status: SERVING} is field 1, varint 1.
  const bool serving = body.size() == 2 && body.begin()[0] == 0x08 && body.begin()[1] == 0x01;
  std::cout << address << (serving ? " SERVING" : " NOT_SERVING") << "\n";
  return serving ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  using vantage::server::ServerOptions;
  CLI::App app{"vantage-server: next-best-view planning over gRPC"};
  ServerOptions flags;
  std::string config_path;
  std::string engine = "fast";
  std::string probe;
  app.add_option("--config", config_path, "YAML file with the same keys as the flags");
  app.add_option("--probe", probe,
                 "check the health of the server at HOST:PORT and exit (0: SERVING)");
  app.add_option("--listen", flags.listen, "HOST:PORT to listen on; port 0 picks a free one")
      ->capture_default_str();
  app.add_option("--max-sessions", flags.max_sessions, "most sessions held at once")
      ->capture_default_str();
  app.add_option("--session-ttl", flags.session_ttl_s,
                 "seconds after which an idle session is evicted; 0 never")
      ->capture_default_str();
  app.add_option("--max-message-mb", flags.max_message_mb, "largest request or response (MiB)")
      ->capture_default_str();
  app.add_option("--threads", flags.threads, "worker threads; 0 is one per core")
      ->capture_default_str();
  app.add_option("--log-level", flags.log_level,
                 "trace, debug, info, warning, error, critical or off")
      ->capture_default_str();
  app.add_option("--grace-period", flags.grace_period_s,
                 "seconds in-flight calls get on SIGTERM/SIGINT")
      ->capture_default_str();
  app.add_option("--max-points", flags.max_points, "most points in one scan")
      ->capture_default_str();
  app.add_option("--engine", engine, "default visibility engine: reference or fast")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!probe.empty()) return Probe(probe);

  // The file gives the base; flags given on the command line win.
  ServerOptions options;
  if (!config_path.empty()) {
    const vantage::Status loaded = vantage::server::LoadServerOptionsYaml(config_path, &options);
    if (!loaded.ok()) {
      std::cerr << "vantage-server: " << loaded.message() << "\n";
      return 2;
    }
  }
  const auto given = [&](const char* name) { return app.count(name) > 0; };
  if (given("--listen")) options.listen = flags.listen;
  if (given("--max-sessions")) options.max_sessions = flags.max_sessions;
  if (given("--session-ttl")) options.session_ttl_s = flags.session_ttl_s;
  if (given("--max-message-mb")) options.max_message_mb = flags.max_message_mb;
  if (given("--threads")) options.threads = flags.threads;
  if (given("--log-level")) options.log_level = flags.log_level;
  if (given("--grace-period")) options.grace_period_s = flags.grace_period_s;
  if (given("--max-points")) options.max_points = flags.max_points;
  if (given("--engine")) {
    const auto kind = vantage::EngineKindFromName(engine);
    if (!kind.ok()) {
      std::cerr << "vantage-server: " << kind.status().message() << "\n";
      return 2;
    }
    options.engine = *kind;
  }
  const vantage::Status valid = vantage::server::ValidateServerOptions(options);
  if (!valid.ok()) {
    std::cerr << "vantage-server: " << valid.message() << "\n";
    return 2;
  }
  // Logs go to stderr; stdout carries only the line with the port.
  spdlog::set_default_logger(spdlog::stderr_color_mt("vantage"));
  spdlog::set_level(spdlog::level::from_str(options.log_level));

  // Block the stop signals in every thread; this one waits for them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  auto server = vantage::server::VantageServer::Start(options);
  if (!server.ok()) {
    std::cerr << "vantage-server: " << server.status().message() << "\n";
    return 1;
  }
  const std::string host = options.listen.substr(0, options.listen.rfind(':'));
  // Scripts read this line to find the port.
  std::printf("vantage-server listening on %s:%d\n", host.c_str(), (*server)->port());
  std::fflush(stdout);
  spdlog::info("serving on {}:{} ({} max sessions, session ttl {} s)", host, (*server)->port(),
               options.max_sessions, options.session_ttl_s);

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  spdlog::info("received {}, draining for up to {} s", strsignal(signal_number),
               options.grace_period_s);
  (*server)->Shutdown(std::chrono::milliseconds(std::int64_t(options.grace_period_s * 1000)));
  server->reset();
  spdlog::info("stopped");
  return 0;
}
