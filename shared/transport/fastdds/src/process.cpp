#include "clickgo/fastdds/process.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <memory>
#include <mutex>

namespace clickgo::fastdds {

void prepareProcess() {
  static std::once_flag once;
  std::call_once(once, [] {
    namespace dds = eprosima::fastdds::dds;
    auto consumer = std::make_unique<dds::StdoutErrConsumer>();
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
