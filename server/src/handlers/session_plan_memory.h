// A plan's (or a path's) large buffers, reserved against the session store's budgets until the
// call returns.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "session_store.h"
#include "vantage/planner.h"

namespace vantage::server::handlers {

// The plan's large buffers, reserved against the session store's budgets until the plan returns.
class SessionPlanMemory final : public PlanMemory {
 public:
  SessionPlanMemory(SessionStore& store, const Session& session, const Tenant& tenant)
      : store_(store), session_(session), tenant_(tenant) {}
  Status Reserve(std::uint64_t bytes, const std::string& what) override {
    StatusOr<SessionStore::Reservation> reserved = store_.Reserve(session_, tenant_, bytes);
    if (!reserved.ok()) {
      return Status(reserved.status().code(), what + ": " + reserved.status().message());
    }
    held_.push_back(std::move(*reserved));
    return Status::Ok();
  }
  std::uint64_t Available() const override { return store_.Available(session_, tenant_); }

 private:
  SessionStore& store_;
  const Session& session_;
  const Tenant& tenant_;
  std::vector<SessionStore::Reservation> held_;
};

}  // namespace vantage::server::handlers
