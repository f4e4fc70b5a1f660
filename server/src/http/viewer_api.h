// The browser view's HTTP side: the page and its scripts (files installed with the server), and a
// small API a caller reaches with the same bearer token as on gRPC (an admin sees every session):
//
//   GET /api/sessions                   the caller's sessions (JSON)
//   GET /api/sessions/ID                one session: its workspace, scans (poses in order, occupied
//                                       voxels after each) and last plan's ranked views (JSON)
//   GET /api/sessions/ID/voxels?class=occupied|frontier|unknown&coarsen=K
//                                       the voxels' centres as little-endian float32 x, y, z
//                                       (X-Voxel-Size, X-Voxel-Count), K x K x K voxels in one
#pragma once

#include <string>

#include "security/auth.h"

namespace httplib {
class Server;
}

namespace vantage::server {

class SessionStore;

struct ViewerOptions {
  std::string files_dir;                // index.html, viewer.js, three.min.js; empty: no page
  const Authenticator* auth = nullptr;  // null: no auth file
  // Without an auth file the API answers loopback callers only, unless this is set.
  bool remote_without_auth = false;
};

void AddViewerRoutes(httplib::Server* server, SessionStore* sessions, const ViewerOptions& options);

}  // namespace vantage::server
