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
#include "vantage/ray_walk.h"
#include "vantage/wire/credentials.h"

namespace {

// --probe: asks the server at `address` for its overall health (grpc.health.v1.Health/Check
// with an empty request) and exits 0 only for SERVING: the container's HEALTHCHECK.
int Probe(const std::string& address, const vantage::wire::TlsFiles& tls) {
  const auto credentials = vantage::wire::ChannelCredentialsFor(tls);
  if (!credentials.ok()) {
    std::cerr << "vantage-server --probe: " << credentials.status().message() << "\n";
    return 1;
  }
  grpc::GenericStub stub(grpc::CreateChannel(address, *credentials));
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
  using vantage::server::ServerOption;
  using vantage::server::ServerOptions;
  CLI::App app{"vantage-server: next-best-view planning over gRPC"};
  std::string config_path;
  std::string probe;
  std::string probe_ca;
  bool options_markdown = false;
  const auto help = [](const std::string& name) {
    for (const vantage::server::CommandLineFlag& flag : vantage::server::CommandLineOnlyFlags()) {
      if (flag.name == name) return flag.help;
    }
    return std::string();
  };
  app.add_option("--config", config_path, help("config"))->type_name("FILE");
  app.add_option("--probe", probe, help("probe"))->type_name("HOST:PORT");
  app.add_option("--tls-ca", probe_ca, help("tls-ca"))->type_name("FILE");
  app.add_flag("--options-markdown", options_markdown, help("options-markdown"));
  // The options' flags come from their table; values stay text until they are read over the file.
  const ServerOptions defaults;
  const std::vector<ServerOption>& table = vantage::server::ServerOptionTable();
  std::vector<std::string> texts(table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    app.add_option("--" + table[i].name, texts[i], table[i].help)
        ->type_name(table[i].value_name)
        ->default_str(table[i].get(defaults));
  }
  CLI11_PARSE(app, argc, argv);
  if (options_markdown) {
    std::cout << vantage::server::ServerOptionsMarkdown();
    return 0;
  }

  // The file gives the base; flags given on the command line win.
  ServerOptions options;
  if (!config_path.empty()) {
    const vantage::Status loaded = vantage::server::LoadServerOptionsYaml(config_path, &options);
    if (!loaded.ok()) {
      std::cerr << "vantage-server: " << loaded.message() << "\n";
      return 2;
    }
  }
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (app.count("--" + table[i].name) == 0) continue;
    const vantage::Status set = table[i].set(texts[i], &options);
    if (!set.ok()) {
      std::cerr << "vantage-server: " << set.message() << "\n";
      return 2;
    }
  }
  if (!probe.empty()) return Probe(probe, {probe_ca, options.tls_cert, options.tls_key});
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
  if (const vantage::server::HttpListener* metrics = (*server)->metrics_listener()) {
    std::printf("vantage-server metrics on %s:%d\n", metrics->host().c_str(), metrics->port());
  }
  std::fflush(stdout);
  spdlog::info("serving on {}:{} ({} max sessions, session ttl {} s, ray walk {})", host,
               (*server)->port(), options.max_sessions, options.session_ttl_s,
               vantage::RayWalkName(vantage::DefaultRayWalk()));

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  spdlog::info("received {}, draining for up to {} s", strsignal(signal_number),
               options.grace_period_s);
  (*server)->Shutdown(std::chrono::milliseconds(std::int64_t(options.grace_period_s * 1000)));
  server->reset();
  spdlog::info("stopped");
  return 0;
}
