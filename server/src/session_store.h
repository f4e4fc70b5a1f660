// Sessions: one partial model each, with its sensor and robot, behind its own lock.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <vector>

#include "vantage/partial_model.h"
#include "vantage/robot.h"
#include "vantage/sensor.h"

namespace vantage::server {

// Everything a session is built from, validated.
struct SessionSettings {
  PartialModelConfig model;
  SensorConfig sensor;
  FreeFlyerConfig robot;
};

Status ValidateSessionSettings(const SessionSettings& settings);

struct Session {
  Session(std::string session_id, SessionSettings session_settings, PartialModel partial_model,
          std::int64_t now_ms)
      : id(std::move(session_id)),
        settings(std::move(session_settings)),
        model(std::move(partial_model)),
        sensor(settings.sensor),
        robot(settings.robot),
        created_ms(now_ms),
        last_used_ms(now_ms) {}

  const std::string id;
  const SessionSettings settings;
  // Writers (integration) take it exclusively; readers (planning, export) share it and so see a
  // consistent model.
  mutable std::shared_mutex model_mutex;
  PartialModel model;
  const Sensor sensor;
  const FreeFlyer robot;
  const std::int64_t created_ms;
  std::atomic<std::int64_t> last_used_ms;

  // The best score of the session's first plan with each metric, for relative stop criteria.
  double FirstBestScore(const std::string& metric, double current_best);

 private:
  std::mutex first_best_mutex_;
  std::map<std::string, double> first_best_score_;
};

class SessionStore {
 public:
  using Clock = std::function<std::int64_t()>;  // milliseconds
  static std::int64_t SystemNowMs();

  // ttl_ms <= 0: sessions never expire.
  SessionStore(std::size_t max_sessions, std::int64_t ttl_ms, Clock clock = SystemNowMs);

  // resource_exhausted when max_sessions are live; invalid_argument for bad settings or a
  // requested id that is not 32 lower-case hex digits; already_exists for a taken one. An empty
  // requested id: a new random one.
  StatusOr<std::shared_ptr<Session>> Create(const SessionSettings& settings,
                                            const std::string& requested_id = "");
  // not_found for an unknown id; marks the session used.
  StatusOr<std::shared_ptr<Session>> Get(const std::string& id);
  Status Delete(const std::string& id);
  std::vector<std::shared_ptr<Session>> List() const;
  std::size_t size() const;
  // Removes the sessions idle for longer than the ttl; returns their ids.
  std::vector<std::string> EvictIdle();

  std::int64_t now_ms() const { return clock_(); }

 private:
  const std::size_t max_sessions_;
  const std::int64_t ttl_ms_;
  const Clock clock_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
};

// 128 random bits from the operating system, as 32 lower-case hex digits.
std::string NewSessionId();
bool IsSessionId(const std::string& text);

}  // namespace vantage::server
