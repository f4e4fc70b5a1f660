// Who is calling: tenants named in an auth file (YAML) with the SHA-256 of their bearer tokens,
// never the tokens themselves. A call's `authorization: Bearer <token>` metadata names its tenant.
//
//   tenants:
//     - name: lab-a
//       token_sha256: 9f86d0...   # 64 hex digits: printf %s TOKEN | sha256sum
//       admin: false               # admins see and reach every tenant's sessions
//       max_sessions: 8            # 0 (the default): only the server's own limit
//       max_memory_mb: 4096        # its sessions together; 0 (the default): only the server's
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/status.h"

namespace vantage::server {

// The caller of one call. Without an auth file every caller is the anonymous tenant, which owns
// every session.
struct Tenant {
  std::string name;  // empty: anonymous (no auth file)
  bool admin = false;
  std::size_t max_sessions = 0;   // 0: no quota of its own
  std::size_t max_memory_mb = 0;  // its sessions' memory together; 0: no quota of its own

  // Whether this caller may reach a session owned by `owner`.
  bool Reaches(const std::string& owner) const { return admin || owner == name; }
  // The tenant as log lines name it.
  const char* LogName() const { return name.empty() ? "-" : name.c_str(); }
};

using TokenHash = std::array<std::uint8_t, 32>;
TokenHash Sha256(std::string_view data);

class Authenticator {
 public:
  // Reads the auth file; a missing file, bad YAML, an unknown key, a bad hash, a repeated name or
  // hash are invalid_argument naming the file and the entry.
  static StatusOr<Authenticator> Load(const std::string& path);
  // The same from the file's text; `where` begins every message ("auth-file PATH").
  static StatusOr<Authenticator> Parse(const std::string& text, const std::string& where);
  explicit Authenticator(std::vector<std::pair<Tenant, TokenHash>> tenants);

  // The tenant whose token `authorization` carries ("Bearer <token>"); unauthenticated, with one
  // message whether the token is missing or wrong. Every tenant's hash is compared, each in
  // constant time, so the time says nothing about which (if any) came close.
  StatusOr<Tenant> Authenticate(std::string_view authorization) const;
  std::size_t size() const { return tenants_.size(); }
  // The tenants, without their hashes (for the metrics' quotas).
  std::vector<Tenant> Tenants() const {
    std::vector<Tenant> tenants;
    for (const auto& [tenant, hash] : tenants_) tenants.push_back(tenant);
    return tenants;
  }

 private:
  std::vector<std::pair<Tenant, TokenHash>> tenants_;
};

}  // namespace vantage::server
