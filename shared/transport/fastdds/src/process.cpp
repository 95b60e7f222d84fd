#include "clickgo/fastdds/process.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <memory>
#include <mutex>
#include <set>
#include <string>

namespace clickgo::fastdds {

namespace {

std::mutex expected_mutex;
std::multiset<std::string> expected_errors;  ///< guarded by expected_mutex

/// Fast DDS's stderr consumer, without the errors ClickGo expects.
class QuietConsumer : public eprosima::fastdds::dds::StdoutErrConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    if (entry.kind == eprosima::fastdds::dds::Log::Kind::Error) {
      std::lock_guard<std::mutex> lock(expected_mutex);
      for (const auto& fragment : expected_errors) {
        if (entry.message.find(fragment) != std::string::npos) {
          return;
        }
      }
    }
    StdoutErrConsumer::Consume(entry);
  }
};

}  // namespace

void expectFastDdsError(const std::string& fragment) {
  std::lock_guard<std::mutex> lock(expected_mutex);
  expected_errors.insert(fragment);
}

void forgetFastDdsError(const std::string& fragment) {
  std::lock_guard<std::mutex> lock(expected_mutex);
  auto it = expected_errors.find(fragment);
  if (it != expected_errors.end()) {
    expected_errors.erase(it);
  }
}

void prepareProcess() {
  static std::once_flag once;
  std::call_once(once, [] {
    namespace dds = eprosima::fastdds::dds;
    auto consumer = std::make_unique<QuietConsumer>();
    consumer->stderr_threshold(dds::Log::Kind::Info);  // everything it prints goes to stderr
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::move(consumer));
    // Fast DDS warns about recoverable conditions an operator cannot act on (a busy reader's
    // shared-memory buffer reused, a dead process's port reset): errors only by default.
    const char* level = std::getenv("CLICKGO_DDS_LOG");
    dds::Log::Kind kind = dds::Log::Kind::Error;
    if (level != nullptr && std::strcmp(level, "warning") == 0) {
      kind = dds::Log::Kind::Warning;
    } else if (level != nullptr && std::strcmp(level, "info") == 0) {
      kind = dds::Log::Kind::Info;
    }
    dds::Log::SetVerbosity(kind);

    namespace xml = eprosima::fastrtps::xmlparser;
    dds::DomainParticipantFactory::get_instance()->load_profiles();
    eprosima::fastrtps::LibrarySettingsAttributes settings =
        xml::XMLProfileManager::library_settings();
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    xml::XMLProfileManager::library_settings(settings);
  });
}

}  // namespace clickgo::fastdds
