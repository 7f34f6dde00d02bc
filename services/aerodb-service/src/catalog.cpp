#include "catalog.hpp"

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/error.hpp"

namespace vdt::aerodb_service {
namespace {
int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

template <size_t N>
bool fits(const eprosima::fastrtps::fixed_string<N>&, const std::string& s) {
  return s.size() <= N;
}
}  // namespace

Entry inspect(const Source& source) {
  Entry e;
  e.source = source;
  std::error_code ec;
  e.mtime = std::filesystem::last_write_time(source.path, ec);
  e.size = std::filesystem::file_size(source.path, ec);
  try {
    const auto db = aero::read_aerodb(source.path);
    msg::AeroDbAnnouncement a;
    const auto& info = db.info();
    const std::string uri = "file://" + std::filesystem::absolute(source.path).lexically_normal().string();
    const std::string checksum = "sha256:" + aero::content_checksum(db);
    if (!fits(a.db_id(), info.id) || !fits(a.version(), info.version) || !fits(a.uri(), uri))
      throw aero::AeroDbError(source.path.string(), "", "database id, version or path too long to announce");
    a.db_id(info.id);
    a.version(info.version);
    a.format_version(static_cast<uint32_t>(aero::kFormatVersion));
    a.checksum(checksum);
    a.uri(uri);
    a.size_bytes(e.size);
    a.provenance(info.provenance.substr(0, 256));
    a.stamp_ns(now_ns());
    a.active(source.active);
    e.announcement = a;
  } catch (const aero::AeroDbError& err) {
    e.error = err.what();
  } catch (const std::exception& err) {
    e.error = source.path.string() + ": " + err.what();
  }
  return e;
}

bool changed_on_disk(const Entry& entry) {
  std::error_code ec;
  const auto mtime = std::filesystem::last_write_time(entry.source.path, ec);
  if (ec) return entry.announcement.has_value() || entry.error.empty();
  const auto size = std::filesystem::file_size(entry.source.path, ec);
  return mtime != entry.mtime || size != entry.size;
}

}  // namespace vdt::aerodb_service
