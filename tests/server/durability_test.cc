// Durable sessions: the state directory brings every session back after a restart, leaf for leaf;
// a torn last record is dropped, damage is put aside and the others serve; a full disk fails the
// scan and leaves the model as it was; a newer format is refused; and SIGKILLed servers lose no
// acknowledged scan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "service_helpers.h"
#include "state/state_store.h"

namespace vantage::server {
namespace {

namespace fs = std::filesystem;
using test::SmallConfig;
using test::SphereScan;
using ::testing::HasSubstr;

std::string FreshDir(const std::string& name) {
  static int counter = 0;
  const std::string dir = ::testing::TempDir() + "/vantage_state_" + name + "_" +
                          std::to_string(getpid()) + "_" + std::to_string(counter++);
  fs::remove_all(dir);
  return dir;
}

// The scans of a test: the sphere from eyes around it.
v1::IntegrateScanRequest ScanNumber(const std::string& id, int i) {
  const double angle = 0.9 * i;
  v1::IntegrateScanRequest request =
      SphereScan(id, Vec3(std::cos(angle), std::sin(angle), 0.3 * std::sin(2.0 * angle)));
  request.set_sequence(std::uint64_t(i + 1));
  return request;
}

class Client {
 public:
  explicit Client(std::shared_ptr<grpc::Channel> channel)
      : stub_(v1::ViewPlanner::NewStub(std::move(channel))) {}
  std::string Create(const v1::SessionConfig& config = SmallConfig()) {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    *request.mutable_config() = config;
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(&context, request, &session);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return session.session_id();
  }
  grpc::Status Integrate(const v1::IntegrateScanRequest& request,
                         v1::IntegrateScanResponse* response = nullptr) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    v1::IntegrateScanResponse ignored;
    return stub_->IntegrateScan(&context, request, response ? response : &ignored);
  }
  StatusOr<v1::Session> Get(const std::string& id) {
    grpc::ClientContext context;
    v1::GetSessionRequest request;
    request.set_session_id(id);
    v1::Session session;
    const grpc::Status status = stub_->GetSession(&context, request, &session);
    if (!status.ok()) return Status::NotFound(status.error_message());
    return session;
  }
  // The model as an .ot file (full probabilities), or a .bt.
  std::string Export(const std::string& id, v1::ModelFormat format = v1::MODEL_FORMAT_OT) {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_session_id(id);
    request.set_format(format);
    auto reader = stub_->ExportModel(&context, request);
    v1::ModelChunk chunk;
    std::string data;
    while (reader->Read(&chunk)) data += chunk.data();
    EXPECT_TRUE(reader->Finish().ok());
    return data;
  }
  grpc::Status Plan(const std::string& id, v1::PlanViewsResponse* response) {
    grpc::ClientContext context;
    v1::PlanViewsRequest request;
    request.set_session_id(id);
    (*request.mutable_synthesis()->mutable_params())["count"] = "8";
    request.mutable_stop_criteria()->set_min_relative_information(0.5);
    return stub_->PlanViews(&context, request, response);
  }
  // A new session from a model file, sent in chunks of `chunk` bytes.
  grpc::Status Import(const std::string& data, v1::ModelFormat format, v1::Session* session,
                      std::size_t chunk = 1000, bool config_late = false) {
    grpc::ClientContext context;
    auto writer = stub_->ImportModel(&context, session);
    for (std::size_t offset = 0, n = 0; offset < data.size() || n == 0; offset += chunk, ++n) {
      v1::ImportModelChunk message;
      if (n == (config_late ? 1u : 0u)) {
        *message.mutable_config() = SmallConfig();
        message.set_format(format);
      }
      message.set_data(data.substr(offset, chunk));
      if (!writer->Write(message)) break;
    }
    writer->WritesDone();
    return writer->Finish();
  }
  std::size_t Count() {
    grpc::ClientContext context;
    v1::ListSessionsResponse response;
    EXPECT_TRUE(stub_->ListSessions(&context, {}, &response).ok());
    return std::size_t(response.sessions_size());
  }
  grpc::Status Delete(const std::string& id) {
    grpc::ClientContext context;
    v1::DeleteSessionRequest request;
    request.set_session_id(id);
    v1::DeleteSessionResponse response;
    return stub_->DeleteSession(&context, request, &response);
  }

 private:
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

std::unique_ptr<VantageServer> StartWith(const std::string& dir, std::size_t compact_records = 64,
                                         const std::string& fsync = "always") {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  options.state_dir = dir;
  options.compact_records = compact_records;
  options.fsync = fsync;
  StatusOr<std::unique_ptr<VantageServer>> server = VantageServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status().ToString();
  return server.ok() ? std::move(*server) : nullptr;
}

// The model a session would have from exactly these scans, in this order, as an .ot file.
std::string ModelOf(const std::vector<v1::IntegrateScanRequest>& scans) {
  SessionConfig config;
  EXPECT_TRUE(wire::FromProto(SmallConfig(), &config).ok());
  PlanningSession session = PlanningSession::Create(config).value();
  for (const v1::IntegrateScanRequest& request : scans) {
    Scan scan;
    EXPECT_TRUE(wire::FromProto(request, config.robot.sensor_mount, 1 << 24, &scan).ok());
    EXPECT_TRUE(session.Integrate(scan).ok());
  }
  std::ostringstream file;
  EXPECT_TRUE(session.model().Save(file, ModelFormat::kFull).ok());
  return file.str();
}

TEST(Journal, FramesRecordsAndTellsATornTailFromDamage) {
  for (const JournalCodec codec : {JournalCodec::kRaw, JournalCodec::kZstd}) {
    std::string data;
    for (const std::string& payload :
         {std::string("first"), std::string(5000, 'x'), std::string("3")}) {
      data += FrameRecord(payload, codec);
    }
    JournalContents all = ReadJournal(data);
    ASSERT_EQ(all.records.size(), 3u);
    EXPECT_EQ(all.records[1], std::string(5000, 'x'));
    EXPECT_FALSE(all.torn_tail || all.corrupt);
    // Cut anywhere inside the last record: a torn tail, the first two kept.
    const std::size_t last = FrameRecord("3", codec).size();
    for (std::size_t cut = 1; cut < last; ++cut) {
      const JournalContents torn = ReadJournal(data.substr(0, data.size() - cut));
      EXPECT_EQ(torn.records.size(), 2u) << cut;
      EXPECT_TRUE(torn.torn_tail);
      EXPECT_FALSE(torn.corrupt);
      EXPECT_EQ(torn.clean_end, data.size() - last);
    }
    // A flipped byte in the last record: torn; in the middle one: damage.
    std::string flipped = data;
    flipped[flipped.size() - 1] ^= 0x40;
    EXPECT_TRUE(ReadJournal(flipped).torn_tail);
    flipped = data;
    flipped[FrameRecord("first", codec).size() + 20] ^= 0x40;
    const JournalContents damaged = ReadJournal(flipped);
    EXPECT_TRUE(damaged.corrupt);
    EXPECT_EQ(damaged.records.size(), 1u);
  }
}

TEST(StateDirectory, SessionsComeBackLeafForLeafAfterARestart) {
  const std::string dir = FreshDir("restart");
  std::vector<std::string> ids;
  std::vector<std::string> models;
  std::vector<std::vector<v1::IntegrateScanRequest>> scans(2);
  double first_best = 0;
  {
    auto server = StartWith(dir, /*compact_records=*/3);  // compactions happen on the way
    Client client(server->InProcessChannel());
    for (int s = 0; s < 2; ++s) {
      ids.push_back(client.Create());
      for (int i = 0; i < 5 + 2 * s; ++i) {
        scans[std::size_t(s)].push_back(ScanNumber(ids.back(), i));
        ASSERT_TRUE(client.Integrate(scans[std::size_t(s)].back()).ok());
      }
      models.push_back(client.Export(ids.back()));
    }
    v1::PlanViewsResponse plan;
    ASSERT_TRUE(client.Plan(ids[0], &plan).ok());
    first_best = plan.views(0).score();
    EXPECT_TRUE(fs::exists(dir + "/sessions/" + ids[0] + "/snapshot-1.ot"));
  }
  auto server = StartWith(dir, 3);
  Client client(server->InProcessChannel());
  for (int s = 0; s < 2; ++s) {
    const v1::Session session = client.Get(ids[std::size_t(s)]).value();
    EXPECT_EQ(session.stats().scans(), std::uint64_t(5 + 2 * s));
    EXPECT_EQ(client.Export(ids[std::size_t(s)]), models[std::size_t(s)]) << "session " << s;
    EXPECT_EQ(client.Export(ids[std::size_t(s)]), ModelOf(scans[std::size_t(s)]));
  }
  // The stop policy's first best score came back too: a plan now compares with it.
  v1::PlanViewsResponse plan;
  ASSERT_TRUE(client.Plan(ids[0], &plan).ok());
  EXPECT_THAT(plan.stop().detail(), HasSubstr("the first was " + [&] {
                std::ostringstream text;
                text << first_best;
                return text.str();
              }()));
  // A scan sent again (same sequence) counts once.
  v1::IntegrateScanResponse response;
  ASSERT_TRUE(client.Integrate(scans[0].back(), &response).ok());
  EXPECT_TRUE(response.duplicate());
  EXPECT_EQ(client.Export(ids[0]), models[0]);
  // A deleted session's files go, and it stays gone after a restart.
  ASSERT_TRUE(client.Delete(ids[1]).ok());
  EXPECT_FALSE(fs::exists(dir + "/sessions/" + ids[1]));
  server.reset();
  server = StartWith(dir, 3);
  Client again(server->InProcessChannel());
  EXPECT_FALSE(again.Get(ids[1]).ok());
  EXPECT_TRUE(again.Get(ids[0]).ok());
}

TEST(StateDirectory, AScanCutToMaxRayReplaysAsItWasIntegrated) {
  // Rays outside the workspace are cut to max_ray_m; the journal keeps the cut, so a restart
  // with another max_ray_m rebuilds the model that was acknowledged.
  const std::string dir = FreshDir("max_ray");
  std::string id, model;
  {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.threads = 2;
    options.state_dir = dir;
    options.max_ray_m = 0.5;
    auto server = VantageServer::Start(options).value();
    Client client(server->InProcessChannel());
    id = client.Create();
    v1::IntegrateScanRequest scan = ScanNumber(id, 0);
    scan.set_integration_region(v1::INTEGRATION_REGION_EVERYWHERE);
    scan.set_max_range(-1);  // unlimited, as the client asks: the server cuts it to 0.5 m
    ASSERT_TRUE(client.Integrate(scan).ok());
    model = client.Export(id);
    scan.set_max_range(0.5);
    EXPECT_EQ(model, ModelOf({scan}));
  }
  auto server = StartWith(dir);  // max_ray_m back at its default
  Client client(server->InProcessChannel());
  EXPECT_EQ(client.Export(id), model);
}

TEST(StateDirectory, ATornLastRecordIsDroppedAndDamageIsPutAside) {
  const std::string dir = FreshDir("damage");
  std::string torn_id, damaged_id, missing_id, good_id;
  std::vector<v1::IntegrateScanRequest> torn_scans;
  std::string good_model;
  {
    auto server = StartWith(dir);
    Client client(server->InProcessChannel());
    torn_id = client.Create();
    damaged_id = client.Create();
    missing_id = client.Create();
    good_id = client.Create();
    for (int i = 0; i < 3; ++i) {
      torn_scans.push_back(ScanNumber(torn_id, i));
      ASSERT_TRUE(client.Integrate(torn_scans.back()).ok());
      ASSERT_TRUE(client.Integrate(ScanNumber(damaged_id, i)).ok());
      ASSERT_TRUE(client.Integrate(ScanNumber(good_id, i)).ok());
    }
    good_model = client.Export(good_id);
  }
  // Half a record more at the end of one journal (a write cut short by a crash); a byte changed
  // in the middle of another; a session folder without its record.
  {
    std::ofstream(dir + "/sessions/" + torn_id + "/journal-0", std::ios::app | std::ios::binary)
        << FrameRecord(ScanNumber(torn_id, 7).SerializeAsString(), JournalCodec::kRaw)
               .substr(0, 40);
    std::fstream journal(dir + "/sessions/" + damaged_id + "/journal-0",
                         std::ios::in | std::ios::out | std::ios::binary);
    journal.seekp(200);
    journal.put('\x5a');
    fs::remove(dir + "/sessions/" + missing_id + "/session.pb");
  }
  auto server = StartWith(dir);
  Client client(server->InProcessChannel());
  EXPECT_EQ(client.Export(torn_id), ModelOf(torn_scans));
  EXPECT_EQ(client.Export(good_id), good_model);
  EXPECT_FALSE(client.Get(damaged_id).ok());
  EXPECT_FALSE(client.Get(missing_id).ok());
  std::vector<std::string> quarantined;
  for (const auto& entry : fs::directory_iterator(dir + "/quarantine")) {
    quarantined.push_back(entry.path().filename().string().substr(0, 32));
  }
  EXPECT_THAT(quarantined, ::testing::UnorderedElementsAre(damaged_id, missing_id));
  // The torn session goes on from where its acknowledged scans left it.
  ASSERT_TRUE(client.Integrate(ScanNumber(torn_id, 3)).ok());
  torn_scans.push_back(ScanNumber(torn_id, 3));
  EXPECT_EQ(client.Export(torn_id), ModelOf(torn_scans));
}

// A snapshot with a changed byte (OctoMap files carry no checksum: session.pb holds one), or one
// gone, puts its session aside; a missing journal too; the other sessions serve.
TEST(StateDirectory, ADamagedOrMissingSnapshotOrJournalPutsTheSessionAside) {
  const std::string dir = FreshDir("snapshot");
  std::string damaged_id, missing_id, no_journal_id, good_id, good_model;
  {
    auto server = StartWith(dir, /*compact_records=*/2);
    Client client(server->InProcessChannel());
    damaged_id = client.Create();
    missing_id = client.Create();
    no_journal_id = client.Create();
    good_id = client.Create();
    for (const std::string& id : {damaged_id, missing_id, no_journal_id, good_id}) {
      for (int i = 0; i < 3; ++i) ASSERT_TRUE(client.Integrate(ScanNumber(id, i)).ok());
    }
    good_model = client.Export(good_id);
  }
  const std::string snapshot = dir + "/sessions/" + damaged_id + "/snapshot-1.ot";
  ASSERT_TRUE(fs::exists(snapshot));
  {
    std::fstream file(snapshot, std::ios::in | std::ios::out | std::ios::binary);
    file.seekg(std::streamoff(fs::file_size(snapshot) / 2));
    const char byte = char(file.get());
    file.seekp(std::streamoff(fs::file_size(snapshot) / 2));
    file.put(char(byte ^ 0x01));
  }
  fs::remove(dir + "/sessions/" + missing_id + "/snapshot-1.ot");
  fs::remove(dir + "/sessions/" + no_journal_id + "/journal-1");
  auto server = StartWith(dir, 2);
  Client client(server->InProcessChannel());
  EXPECT_EQ(client.Export(good_id), good_model);
  EXPECT_EQ(client.Count(), 1u);
  std::vector<std::string> quarantined;
  for (const auto& entry : fs::directory_iterator(dir + "/quarantine")) {
    quarantined.push_back(entry.path().filename().string().substr(0, 32));
  }
  EXPECT_THAT(quarantined, ::testing::UnorderedElementsAre(damaged_id, missing_id, no_journal_id));
}

// A model exported and imported again is the same model, in either format; the imported session
// survives a restart; bad data creates nothing.
TEST(ImportModel, RoundTripsWithExportAndRefusesBadData) {
  const std::string dir = FreshDir("import");
  std::string original, imported_id;
  {
    auto server = StartWith(dir);
    Client client(server->InProcessChannel());
    const std::string id = client.Create();
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(client.Integrate(ScanNumber(id, i)).ok());
    original = client.Export(id);
    v1::Session session;
    ASSERT_TRUE(client.Import(original, v1::MODEL_FORMAT_OT, &session).ok());
    imported_id = session.session_id();
    EXPECT_EQ(client.Export(imported_id), original);
    EXPECT_GT(session.stats().occupied(), 100u);
    EXPECT_DOUBLE_EQ(session.config().model().resolution(), 0.02);  // the file's
    // .bt: the thresholded model; imported and exported as .bt again, the same file.
    const std::string binary = client.Export(id, v1::MODEL_FORMAT_BT);
    ASSERT_TRUE(client.Import(binary, v1::MODEL_FORMAT_BT, &session).ok());
    EXPECT_EQ(client.Export(session.session_id(), v1::MODEL_FORMAT_BT), binary);
    const std::size_t before = client.Count();
    for (const std::string& bad : {std::string("not a model at all"), original.substr(0, 200)}) {
      const grpc::Status status = client.Import(bad, v1::MODEL_FORMAT_OT, &session);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    }
    const grpc::Status late = client.Import(original, v1::MODEL_FORMAT_OT, &session, 1000, true);
    EXPECT_EQ(late.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(late.error_message(), HasSubstr("first chunk only"));
    EXPECT_EQ(client.Import("", v1::MODEL_FORMAT_OT, &session).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(client.Count(), before);  // nothing was created
  }
  auto server = StartWith(dir);
  Client client(server->InProcessChannel());
  EXPECT_EQ(client.Export(imported_id), original);
}

TEST(StateDirectory, ANewerFormatIsRefusedWithAClearMessage) {
  const std::string dir = FreshDir("format");
  fs::create_directories(dir);
  std::ofstream(dir + "/FORMAT") << "vantage-state 2\n";
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.state_dir = dir;
  const Status status = VantageServer::Start(options).status();
  EXPECT_EQ(status.code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("format 2 by a newer Vantage"));
  std::ifstream format(dir + "/FORMAT");
  std::string line;
  std::getline(format, line);
  EXPECT_EQ(line, "vantage-state 2");  // left as it was
}

// A journal that cannot grow (the disk is full: here a file-size limit) fails the scan with
// RESOURCE_EXHAUSTED and leaves the model unchanged; once there is room the session goes on.
TEST(StateDirectory, AFullDiskFailsTheScanAndLeavesTheModelAsItWas) {
  const std::string dir = FreshDir("full");
  auto server = StartWith(dir);
  Client client(server->InProcessChannel());
  const std::string id = client.Create();
  ASSERT_TRUE(client.Integrate(ScanNumber(id, 0)).ok());
  const std::string before = client.Export(id);
  const auto journal_size = fs::file_size(dir + "/sessions/" + id + "/journal-0");
  signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit tight = old;
  tight.rlim_cur = journal_size + 100;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &tight), 0);
  const grpc::Status full = client.Integrate(ScanNumber(id, 1));
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
  EXPECT_EQ(full.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << full.error_message();
  EXPECT_THAT(full.error_message(), HasSubstr("state directory"));
  EXPECT_EQ(client.Export(id), before);
  EXPECT_EQ(fs::file_size(dir + "/sessions/" + id + "/journal-0"), journal_size);
  ASSERT_TRUE(client.Integrate(ScanNumber(id, 1)).ok());
  EXPECT_EQ(client.Export(id), ModelOf({ScanNumber(id, 0), ScanNumber(id, 1)}));
}

// The real binary, SIGKILLed at a random moment while a client sends scans: after a restart the
// session's model is leaf for leaf the one made of exactly the acknowledged scans (the scan in
// flight at the kill may be there or not, but whole).
void CrashTrials(const std::string& fsync, int trials, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  int with_in_flight = 0, kills_mid_stream = 0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE(fsync + " trial " + std::to_string(trial));
    const std::string dir = FreshDir("crash_" + fsync);
    const std::vector<std::string> args = {
        "--listen", "127.0.0.1:0", "--threads",         "2", "--state-dir", dir,
        "--fsync",  fsync,         "--compact-records", "4", "--log-level", "warning"};
    std::string id;
    std::vector<v1::IntegrateScanRequest> acknowledged;
    std::optional<v1::IntegrateScanRequest> in_flight;
    {
      test::ServerProcess server(args);
      ASSERT_GT(server.port(), 0);
      Client client(grpc::CreateChannel("127.0.0.1:" + std::to_string(server.port()),
                                        grpc::InsecureChannelCredentials()));
      id = client.Create();
      std::atomic<bool> killed{false};
      const auto delay =
          std::chrono::milliseconds(std::uniform_int_distribution<int>(10, 250)(random));
      std::thread killer([&] {
        std::this_thread::sleep_for(delay);
        killed = true;
        kill(server.pid(), SIGKILL);
      });
      for (int i = 0; i < 500 && !killed; ++i) {
        const v1::IntegrateScanRequest request = ScanNumber(id, i);
        in_flight = request;
        if (!client.Integrate(request).ok()) break;
        acknowledged.push_back(request);
        in_flight.reset();
      }
      killer.join();
      server.Wait();
    }
    kills_mid_stream += acknowledged.size() < 500 ? 1 : 0;
    test::ServerProcess restarted(args);
    ASSERT_GT(restarted.port(), 0);
    Client client(grpc::CreateChannel("127.0.0.1:" + std::to_string(restarted.port()),
                                      grpc::InsecureChannelCredentials()));
    const std::string model = client.Export(id);
    std::vector<v1::IntegrateScanRequest> with = acknowledged;
    if (in_flight) with.push_back(*in_flight);
    const bool exact = model == ModelOf(acknowledged);
    const bool with_it = in_flight && model == ModelOf(with);
    EXPECT_TRUE(exact || with_it) << acknowledged.size() << " scans acknowledged";
    with_in_flight += with_it ? 1 : 0;
    fs::remove_all(dir);
  }
  EXPECT_GT(kills_mid_stream, trials / 2);  // the kills did land while scans went in
  ::testing::Test::RecordProperty("trials_" + fsync, trials);
  ::testing::Test::RecordProperty("in_flight_scan_kept_" + fsync, with_in_flight);
}

TEST(Crash, SigkilledServersLoseNoAcknowledgedScanWithFsyncAlways) {
  CrashTrials("always", 20, 20261215);
}

TEST(Crash, SigkilledServersLoseNoAcknowledgedScanWithFsyncInterval) {
  // A SIGKILL leaves the kernel's page cache: with interval, written records survive it (an
  // operating system crash may lose the last second).
  CrashTrials("interval", 20, 42);
}

}  // namespace
}  // namespace vantage::server
