#include "http/viewer_api.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "session_store.h"
#include "vantage/voxel_query.h"

// Last: a macro of its headers (OpenSSL's) breaks Eigen's when they come first.
#include <httplib.h>

namespace vantage::server {
namespace {

using nlohmann::json;

// A voxel answer holds at most this many centres (12 bytes each); more asks for coarsen.
constexpr std::size_t kMaxVoxels = 2'000'000;

// JSON text; bytes that are not UTF-8 (from a query) are replaced rather than thrown on.
std::string Text(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

void Error(httplib::Response* response, int status, const std::string& message) {
  response->status = status;
  response->set_content(Text(json{{"error", message}}), "application/json");
}

bool IsLoopback(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "::ffff:127.0.0.1";
}

// A Host header naming loopback: a page elsewhere whose name was rebound to 127.0.0.1 (DNS
// rebinding) sends its own name, and is refused.
bool NamesLoopback(const std::string& host) {
  const std::string name = host.rfind('[', 0) == 0 ? host.substr(0, host.find(']') + 1)
                                                   : host.substr(0, host.rfind(':'));
  return name == "localhost" || name == "[::1]" || name.rfind("127.", 0) == 0;
}

// The caller, by the request's bearer token (anonymous without an auth file); false with the
// answer set when the request may not go on.
bool Caller(const ViewerOptions& options, const httplib::Request& request,
            httplib::Response* response, Tenant* tenant) {
  if (options.auth == nullptr) {
    if (!options.remote_without_auth &&
        (!IsLoopback(request.remote_addr) || !NamesLoopback(request.get_header_value("Host")))) {
      Error(response, 403,
            "without an auth file the viewer's data goes to loopback callers only "
            "(vantage-server --viewer-remote opens it)");
      return false;
    }
    return true;
  }
  StatusOr<Tenant> found = options.auth->Authenticate(request.get_header_value("Authorization"));
  if (!found.ok()) {
    response->set_header("WWW-Authenticate", "Bearer");
    Error(response, 401, found.status().message());
    return false;
  }
  *tenant = std::move(*found);
  return true;
}

json Vector(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json PoseJson(const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return json{{"position", Vector(pose.translation())},
              {"orientation", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

json Summary(const Session& session, const ViewerHistory& history) {
  return json{{"id", session.id()},
              {"tenant", session.tenant()},
              {"created_unix_ms", session.created_ms()},
              {"scans", history.total_scans},
              {"occupied", history.last.occupied},
              {"unknown", history.last.unknown}};
}

json Details(const Session& session) {
  const SessionConfig& config = session.config();
  const ViewerHistory history = session.history();
  json scans = json::array();
  for (const ViewerScan& scan : history.scans) {
    scans.push_back(json{{"pose", PoseJson(scan.sensor_pose)},
                         {"points", scan.points},
                         {"occupied", scan.occupied},
                         {"unknown", scan.unknown}});
  }
  json views = json::array();
  for (const auto& [pose, score] : history.plan.views) {
    views.push_back(json{{"pose", PoseJson(pose)}, {"score", score}});
  }
  json details = Summary(session, history);
  details["resolution"] = config.model.resolution;
  details["views_shown"] = history.scans.size();  // the first Session::kMaxViewerScans
  details["workspace"] = json{{"min", Vector(config.model.workspace.min)},
                              {"max", Vector(config.model.workspace.max)}};
  details["sensor"] = json{{"horizontal_fov_deg", config.sensor.horizontal_fov_deg},
                           {"vertical_fov_deg", config.sensor.vertical_fov_deg},
                           {"max_depth", config.sensor.max_depth}};
  details["views_taken"] = std::move(scans);
  details["plan"] = json{{"after_scans", history.plan.after_scans}, {"views", std::move(views)}};
  return details;
}

// The session the path names, if the caller reaches it (the same not-found as gRPC's otherwise).
// Looking does not count as using it: a session watched in a browser still expires when idle.
std::shared_ptr<Session> Found(SessionStore* sessions, const Tenant& tenant, const std::string& id,
                               httplib::Response* response) {
  for (std::shared_ptr<Session>& session : sessions->List(tenant)) {
    if (session->id() == id) return std::move(session);
  }
  Error(response, 404, "no session " + id);
  return nullptr;
}

void Voxels(const Session& session, const httplib::Request& request, httplib::Response* response) {
  const std::string wanted =
      request.has_param("class") ? request.get_param_value("class") : "occupied";
  VoxelQuery query;
  if (wanted == "occupied") {
    query.classes = {VoxelFilter::kOccupied};
  } else if (wanted == "frontier") {
    query.classes = {VoxelFilter::kFrontierUnknown};
  } else if (wanted == "unknown") {
    query.classes = {VoxelFilter::kUnknown};
  } else {
    Error(response, 400, "class must be occupied, frontier or unknown");
    return;
  }
  int coarsen = 1;
  if (request.has_param("coarsen")) {
    const std::string text = request.get_param_value("coarsen");
    coarsen = text.size() <= 2 && !text.empty() &&
                      text.find_first_not_of("0123456789") == std::string::npos
                  ? std::stoi(text)
                  : 0;
    if (coarsen < 1 || coarsen > 16) {
      Error(response, 400, "coarsen must be a whole number in [1, 16]");
      return;
    }
  }
  std::shared_ptr<const WorkspaceGrid> grid;
  {
    const Session::ReadAccess planning = session.Read();
    grid = std::make_shared<const WorkspaceGrid>(planning->model());
  }
  const double resolution = session.config().model.resolution;
  const Vec3 origin = session.config().model.workspace.min;
  const double cell = resolution * coarsen;
  std::set<std::tuple<long, long, long>> cells;  // coarse cells holding a voxel of the class
  std::string body;                              // the centres, as float32 x, y, z
  std::size_t count = 0;
  const auto append = [&](const Vec3& centre) {
    const float xyz[3] = {float(centre.x()), float(centre.y()), float(centre.z())};
    body.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));  // little-endian hosts
    ++count;
  };
  VoxelCursor cursor(grid, query);
  std::vector<VoxelRecord> batch;
  while (cursor.Next(65536, &batch)) {
    for (const VoxelRecord& voxel : batch) {
      if (coarsen == 1) {
        append(voxel.centre);
      } else {
        const Vec3 at = (voxel.centre - origin) / cell;
        cells.emplace(long(std::floor(at.x())), long(std::floor(at.y())), long(std::floor(at.z())));
      }
      if (count > kMaxVoxels || cells.size() > kMaxVoxels) {
        Error(response, 413,
              "more than " + std::to_string(kMaxVoxels) + " " + wanted +
                  " voxels at coarsen=" + std::to_string(coarsen) + ": ask for a larger coarsen");
        return;
      }
    }
    batch.clear();
  }
  for (const auto& [x, y, z] : cells) append(origin + cell * Vec3(x + 0.5, y + 0.5, z + 0.5));
  response->set_header("X-Voxel-Size", std::to_string(cell));
  response->set_header("X-Voxel-Count", std::to_string(count));
  response->set_content(std::move(body), "application/octet-stream");
}

void ServeFile(const std::string& dir, const std::string& name, const std::string& type,
               httplib::Response* response) {
  std::ifstream file(std::filesystem::path(dir) / name, std::ios::binary);
  if (!file) {
    Error(response, 404, "the viewer's " + name + " is not installed in " + dir);
    return;
  }
  std::ostringstream text;
  text << file.rdbuf();
  response->set_content(text.str(), type);
}

}  // namespace

void AddViewerRoutes(httplib::Server* server, SessionStore* sessions,
                     const ViewerOptions& options) {
  server->Get("/api/sessions",
              [sessions, options](const httplib::Request& request, httplib::Response& response) {
                Tenant tenant;
                if (!Caller(options, request, &response, &tenant)) return;
                json list = json::array();
                for (const std::shared_ptr<Session>& session : sessions->List(tenant)) {
                  list.push_back(Summary(*session, session->history()));
                }
                response.set_content(Text(json{{"sessions", std::move(list)}}), "application/json");
              });
  server->Get(R"(/api/sessions/([0-9a-f]{1,64}))",
              [sessions, options](const httplib::Request& request, httplib::Response& response) {
                Tenant tenant;
                if (!Caller(options, request, &response, &tenant)) return;
                if (auto session = Found(sessions, tenant, request.matches[1], &response)) {
                  response.set_content(Text(Details(*session)), "application/json");
                }
              });
  server->Get(R"(/api/sessions/([0-9a-f]{1,64})/voxels)",
              [sessions, options](const httplib::Request& request, httplib::Response& response) {
                Tenant tenant;
                if (!Caller(options, request, &response, &tenant)) return;
                if (auto session = Found(sessions, tenant, request.matches[1], &response)) {
                  Voxels(*session, request, &response);
                }
              });
  if (options.files_dir.empty()) return;
  // The page loads nothing from another host: three.js is Debian's, installed beside it.
  const std::string dir = options.files_dir;
  const std::pair<const char*, const char*> files[] = {
      {"index.html", "text/html; charset=utf-8"},
      {"viewer.js", "text/javascript; charset=utf-8"},
      {"three.min.js", "text/javascript; charset=utf-8"},
      {"OrbitControls.js", "text/javascript; charset=utf-8"}};
  for (const auto& [name, type] : files) {
    const std::string file = name, content_type = type;
    server->Get("/" + file,
                [dir, file, content_type](const httplib::Request&, httplib::Response& response) {
                  ServeFile(dir, file, content_type, &response);
                });
  }
  server->Get("/", [dir](const httplib::Request&, httplib::Response& response) {
    ServeFile(dir, "index.html", "text/html; charset=utf-8", &response);
  });
}

}  // namespace vantage::server
