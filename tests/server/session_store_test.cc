#include "session_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "vantage/wire/session_id.h"

namespace vantage::server {
namespace {

TEST(SessionIds, Are32HexDigitsAndDistinct) {
  std::set<std::string> seen;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = wire::NewSessionId();
    ASSERT_EQ(id.size(), 32u);
    EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos);
    seen.insert(id);
  }
  EXPECT_EQ(seen.size(), 1000u);
}

class SessionStoreTest : public ::testing::Test {
 protected:
  std::int64_t now_ = 1000;
  SessionStore store_{3, /*ttl_ms=*/500, [this] { return now_; }};
};

TEST_F(SessionStoreTest, CreateGetDelete) {
  const auto session = store_.Create({}).value();
  EXPECT_EQ(store_.Get(session->id()).value(), session);
  EXPECT_EQ(store_.size(), 1u);
  EXPECT_TRUE(store_.Delete(session->id()).ok());
  EXPECT_EQ(store_.Get(session->id()).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_.Delete(session->id()).code(), StatusCode::kNotFound);
}

TEST_F(SessionStoreTest, RefusesMoreThanTheMaximum) {
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(store_.Create({}).ok());
  const Status full = store_.Create({}).status();
  EXPECT_EQ(full.code(), StatusCode::kResourceExhausted);
  EXPECT_NE(full.message().find("maximum of 3"), std::string::npos);
}

TEST_F(SessionStoreTest, TakesARequestedIdOnce) {
  const std::string id(32, 'a');
  EXPECT_EQ(store_.Create({}, id).value()->id(), id);
  EXPECT_EQ(store_.Create({}, id).status().code(), StatusCode::kAlreadyExists);
  for (const std::string& bad :
       std::vector<std::string>{"abc", std::string(32, 'A'), std::string(31, 'a') + "-"}) {
    const Status status = store_.Create({}, bad).status();
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(status.message().find("session_id"), std::string::npos);
  }
  EXPECT_EQ(store_.size(), 1u);
}

TEST_F(SessionStoreTest, RejectsBadSettings) {
  SessionConfig settings;
  settings.model.resolution = -1;
  EXPECT_EQ(store_.Create(settings).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_.size(), 0u);
}

TEST_F(SessionStoreTest, EvictsOnlyIdleSessions) {
  const auto idle = store_.Create({}).value();
  const auto busy = store_.Create({}).value();
  now_ += 400;
  ASSERT_TRUE(store_.Get(busy->id()).ok());  // touched at 1400
  now_ += 200;                               // idle for 600, busy for 200
  const std::vector<std::string> evicted = store_.EvictIdle();
  ASSERT_EQ(evicted.size(), 1u);
  EXPECT_EQ(evicted[0], idle->id());
  EXPECT_EQ(store_.Get(idle->id()).status().code(), StatusCode::kNotFound);
  EXPECT_TRUE(store_.Get(busy->id()).ok());
}

TEST(SessionStore, ZeroTtlNeverEvicts) {
  std::int64_t now = 0;
  SessionStore store(2, 0, [&] { return now; });
  ASSERT_TRUE(store.Create({}).ok());
  now += 1'000'000'000;
  EXPECT_TRUE(store.EvictIdle().empty());
}

// An evicted session's files go with it, or to DIR/evicted/ when so configured.
TEST(SessionStore, EvictionRemovesOrKeepsTheSessionsFiles) {
  namespace fs = std::filesystem;
  for (const bool keep : {false, true}) {
    SCOPED_TRACE(keep ? "kept" : "removed");
    const std::string dir = ::testing::TempDir() + "/vantage_evict_" + std::to_string(getpid()) +
                            (keep ? "_keep" : "_remove");
    fs::remove_all(dir);
    StateOptions options;
    options.dir = dir;
    options.keep_evicted = keep;
    std::unique_ptr<StateStore> state = StateStore::Open(options).value();
    std::int64_t now = 0;
    SessionStore store(
        4, /*ttl_ms=*/100, [&] { return now; }, state.get());
    const std::string id = store.Create({}).value()->id();
    ASSERT_TRUE(fs::exists(dir + "/sessions/" + id + "/session.pb"));
    now += 1000;
    ASSERT_EQ(store.EvictIdle(), std::vector<std::string>{id});
    EXPECT_FALSE(fs::exists(dir + "/sessions/" + id));
    EXPECT_EQ(fs::exists(dir + "/evicted/" + id + "/session.pb"), keep);
    EXPECT_TRUE(state->Recover().empty());  // not brought back by a restart
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace vantage::server
