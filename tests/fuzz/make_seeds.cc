// Writes the harnesses' seed corpora (tests/fuzz/corpus): a few valid inputs of each kind, from
// which the fuzzer mutates. Run after a proto change:  build/tests/fuzz/fuzz_make_seeds
// tests/fuzz/corpus
#include <google/protobuf/util/delimited_message_util.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "state/state_store.h"
#include "vantage/partial_model.h"
#include "vantage/registry.h"
#include "vantage/v1/planner.pb.h"
#include "vantage/wire/conversions.h"

namespace {

namespace fs = std::filesystem;
namespace v1 = ::vantage::v1;
using vantage::Vec3;

fs::path root;

void Write(const std::string& harness, const std::string& name, const std::string& bytes) {
  fs::create_directories(root / harness);
  std::ofstream(root / harness / name, std::ios::binary) << bytes;
}

// An RPC's seed: its number (as fuzz_rpc_requests picks it), then the request.
void WriteRpc(int rpc, const std::string& name, const google::protobuf::Message& request) {
  Write("rpc_requests", name, std::string(1, char(rpc)) + request.SerializeAsString());
}

v1::SessionConfig SmallConfig() {
  v1::SessionConfig config;
  config.mutable_model()->set_resolution(0.02);
  config.mutable_sensor()->set_width(32);
  config.mutable_sensor()->set_height(24);
  return config;
}

// A coarse scan of a sphere of 0.15 m at the origin from 0.6 m along +z, in the sensor frame.
v1::IntegrateScanRequest SphereScan() {
  std::vector<Vec3> points;
  for (int i = 0; i < 64; ++i) {
    const double a = (i % 8) / 7.0 - 0.5, b = (i / 8) / 7.0 - 0.5;
    points.emplace_back(0.2 * a, 0.2 * b, 0.6 - 0.15 * std::sqrt(1 - a * a - b * b));
  }
  v1::IntegrateScanRequest request;
  request.set_points(vantage::wire::PointsToBytes(points));
  request.set_frame(v1::FRAME_SENSOR);
  vantage::wire::ToProto(vantage::LookAt({0, 0, 0.6}, {0, 0, 0}), request.mutable_sensor_pose());
  return request;
}

// A small model file with some occupied and free voxels.
std::string ModelFile(vantage::ModelFormat format) {
  vantage::SessionConfig config;
  config.model.resolution = 0.05;
  vantage::PartialModel model = vantage::PartialModel::Create(config.model).value();
  vantage::Scan scan;
  if (!vantage::wire::FromProto(SphereScan(), vantage::Pose::Identity(), 1 << 20, &scan).ok()) {
    throw std::runtime_error("the seed scan does not convert");
  }
  vantage::PlanningSession session =
      vantage::PlanningSession::Restore(config, std::move(model), {}).value();
  (void)session.Integrate(scan).value();
  std::ostringstream file;
  if (!session.model().Save(file, format).ok()) throw std::runtime_error("save failed");
  return file.str();
}

void RpcSeeds() {
  v1::CreateSessionRequest create;
  *create.mutable_config() = SmallConfig();
  WriteRpc(0, "create_small", create);
  v1::Box* workspace = create.mutable_config()->mutable_model()->mutable_workspace();
  workspace->mutable_min()->set_x(-0.3), workspace->mutable_min()->set_y(-0.3);
  workspace->mutable_max()->set_x(0.3), workspace->mutable_max()->set_y(0.3);
  workspace->mutable_max()->set_z(0.4);
  create.mutable_config()->mutable_model()->set_unknown_min(0.3);
  create.mutable_config()->mutable_robot()->set_rotation_weight(0.5);
  create.set_session_id("00112233445566778899aabbccddeeff");
  WriteRpc(0, "create_workspace_id", create);
  // Robots: a two-joint DH arm, a URDF arm, a turntable with a rail.
  v1::CreateSessionRequest arm;
  *arm.mutable_config() = SmallConfig();
  for (int i = 0; i < 2; ++i) {
    v1::DhRow* row = arm.mutable_config()->mutable_robot()->mutable_arm()->add_dh();
    row->set_a(0.4), row->set_alpha(i == 0 ? M_PI / 2 : 0), row->set_d(0.1);
  }
  WriteRpc(0, "create_dh_arm", arm);
  v1::ArmRobot* urdf = arm.mutable_config()->mutable_robot()->mutable_arm();
  urdf->Clear();
  urdf->set_urdf(
      "<robot name=\"r\"><link name=\"base\"/><link name=\"tool\"/><joint name=\"j\" "
      "type=\"revolute\"><parent link=\"base\"/><child link=\"tool\"/><origin xyz=\"0 0 "
      "0.5\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
      "velocity=\"1\"/></joint></robot>");
  urdf->set_base_link("base");
  urdf->set_tip_link("tool");
  WriteRpc(0, "create_urdf_arm", arm);
  v1::CreateSessionRequest table;
  *table.mutable_config() = SmallConfig();
  v1::TurntableRobot* turntable = table.mutable_config()->mutable_robot()->mutable_turntable();
  vantage::wire::ToProto(vantage::LookAt({0.8, 0, 0.3}, {0, 0, 0}),
                         turntable->mutable_sensor_pose());
  turntable->set_rail_max(0.2);
  WriteRpc(0, "create_turntable", table);
  WriteRpc(1, "get", v1::GetSessionRequest());
  WriteRpc(2, "list", v1::ListSessionsRequest());
  WriteRpc(3, "delete", v1::DeleteSessionRequest());
  v1::IntegrateScanRequest scan = SphereScan();
  WriteRpc(4, "integrate_sensor_frame", scan);
  scan.set_max_range(0.5);
  scan.set_miss_directions(vantage::wire::PointsToBytes({Vec3(0, 0, 1), Vec3(0.1, 0, 0.995)}));
  scan.set_integration_region(v1::INTEGRATION_REGION_EVERYWHERE);
  scan.set_sequence(7);
  WriteRpc(4, "integrate_misses_everywhere", scan);
  for (const vantage::SynthesisInfo& synthesis : vantage::RegisteredSynthesisMethods()) {
    v1::PlanViewsRequest plan;
    plan.mutable_synthesis()->set_name(synthesis.name);
    for (const vantage::ParamSpec& spec : synthesis.params) {
      if (spec.name == "count" || spec.name == "max_candidates") {
        (*plan.mutable_synthesis()->mutable_params())[spec.name] = "8";
      }
    }
    plan.set_top_k(3);
    WriteRpc(5, "plan_" + synthesis.name, plan);
  }
  for (const vantage::MetricInfo& metric : vantage::RegisteredMetrics()) {
    v1::PlanViewsRequest plan;
    (*plan.mutable_synthesis()->mutable_params())["count"] = "4";
    plan.mutable_metric()->set_name(metric.name);
    plan.set_engine(v1::ENGINE_REFERENCE);
    plan.mutable_stop_criteria()->set_min_relative_information(0.2);
    plan.mutable_stop_criteria()->set_max_scans(5);
    plan.set_motion_cost_weight(0.1);
    plan.set_min_overlap(0.1);
    vantage::wire::ToProto(vantage::LookAt({0, 0.6, 0}, {0, 0, 0}),
                           plan.mutable_current_robot_pose());
    WriteRpc(5, "plan_metric_" + metric.name, plan);
    v1::EvaluateViewsRequest evaluate;
    vantage::wire::ToProto(vantage::LookAt({0.6, 0, 0}, {0, 0, 0}), evaluate.add_sensor_poses());
    vantage::wire::ToProto(vantage::LookAt({0, 0, -0.6}, {0, 0, 0}), evaluate.add_sensor_poses());
    evaluate.mutable_metric()->set_name(metric.name);
    WriteRpc(6, "evaluate_" + metric.name, evaluate);
  }
  WriteRpc(7, "list_methods", v1::ListMethodsRequest());
  v1::ExportModelRequest export_bt;
  export_bt.set_format(v1::MODEL_FORMAT_BT);
  WriteRpc(8, "export_bt", export_bt);
  v1::ExportModelRequest export_ot;
  export_ot.set_format(v1::MODEL_FORMAT_OT);
  WriteRpc(8, "export_ot", export_ot);
  v1::GetVoxelsRequest voxels;
  voxels.add_classes(v1::VOXEL_CLASS_OCCUPIED);
  voxels.add_classes(v1::VOXEL_CLASS_FRONTIER_UNKNOWN);
  voxels.set_batch_size(100);
  WriteRpc(9, "voxels_occupied_frontier", voxels);
  voxels.mutable_box()->mutable_min()->set_x(-0.1);
  voxels.mutable_box()->mutable_max()->set_x(0.1);
  voxels.mutable_box()->mutable_max()->set_y(0.1);
  voxels.mutable_box()->mutable_max()->set_z(0.1);
  voxels.add_classes(v1::VOXEL_CLASS_FREE);
  WriteRpc(9, "voxels_box", voxels);
  for (const auto& [format, name] :
       {std::pair{vantage::ModelFormat::kBinary, "bt"}, {vantage::ModelFormat::kFull, "ot"}}) {
    const std::string file = ModelFile(format);
    std::string chunks;
    google::protobuf::io::StringOutputStream out(&chunks);
    v1::ImportModelChunk first;
    *first.mutable_config() = SmallConfig();
    first.set_format(format == vantage::ModelFormat::kBinary ? v1::MODEL_FORMAT_BT
                                                             : v1::MODEL_FORMAT_OT);
    first.set_data(file.substr(0, file.size() / 2));
    v1::ImportModelChunk second;
    second.set_data(file.substr(file.size() / 2));
    google::protobuf::util::SerializeDelimitedToZeroCopyStream(first, &out);
    google::protobuf::util::SerializeDelimitedToZeroCopyStream(second, &out);
    Write("rpc_requests", std::string("import_") + name, std::string(1, char(10)) + chunks);
  }
}

void ModelSeeds() {
  Write("model_import", "model_bt",
        std::string(1, '\0') + ModelFile(vantage::ModelFormat::kBinary));
  Write("model_import", "model_ot", std::string(1, '\1') + ModelFile(vantage::ModelFormat::kFull));
}

void StrategySeeds() {
  auto write = [](const std::string& name, const std::vector<vantage::ParamSpec>& specs) {
    std::string text = name + "\n";
    for (const vantage::ParamSpec& spec : specs)
      text += spec.name + "=" + spec.default_value + "\n";
    Write("strategy_params", name, text);
  };
  for (const vantage::MetricInfo& metric : vantage::RegisteredMetrics()) {
    write(metric.name, metric.params);
  }
  for (const vantage::SynthesisInfo& synthesis : vantage::RegisteredSynthesisMethods()) {
    write(synthesis.name, synthesis.params);
  }
}

void ConfigSeeds() {
  Write("server_config", "full.yaml",
        "listen: 127.0.0.1:0\nmax_sessions: 8\nsession-ttl-s: 60\nmax_message_mb: 16\n"
        "threads: 2\nlog_level: warn\nmax_points: 100000\nmax_memory_mb: 2048\n"
        "max_session_mb: 512\nmax_ray_m: 10\nmax_plan_rays: 1000000\nengine: reference\n"
        "fsync: interval\njournal_codec: zstd\ncompact_records: 4\n");
  Write("server_config", "empty.yaml", "");
  Write("server_config", "tls.yaml",
        "tls_cert: /nonexistent/cert.pem\ntls_key: /nonexistent/key.pem\n");
  Write("auth_file", "two_tenants.yaml",
        "tenants:\n"
        "  - name: lab-a\n"
        "    token_sha256: 9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08\n"
        "    max_sessions: 4\n"
        "    max_memory_mb: 512\n"
        "  - name: ops\n"
        "    token_sha256: 60303ae22b998861bce3b28f33eec1be758a213c86c93c076dbe9f558c11c752\n"
        "    admin: true\n");
  Write("auth_file", "flow.yaml",
        "{tenants: [{name: x, token_sha256: "
        "2d711642b726b04401627ca9fbac32f5c8530fb1903cc4db02258717921a4881}]}\n");
}

void JournalSeeds() {
  v1::IntegrateScanRequest scan = SphereScan();
  scan.set_session_id("seed-session");
  scan.set_sequence(1);
  const std::string raw =
      vantage::server::FrameRecord(scan.SerializeAsString(), vantage::server::JournalCodec::kRaw);
  scan.set_sequence(2);
  const std::string zstd =
      vantage::server::FrameRecord(scan.SerializeAsString(), vantage::server::JournalCodec::kZstd);
  Write("journal", "raw_then_zstd", raw + zstd);
  Write("journal", "torn_tail", raw + zstd.substr(0, zstd.size() / 2));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  root = argv[1];
  RpcSeeds();
  ModelSeeds();
  StrategySeeds();
  ConfigSeeds();
  JournalSeeds();
  return 0;
}
