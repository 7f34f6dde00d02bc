#include "catalog.hpp"

#include <fstream>
#include <sstream>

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

// The largest content the bus type carries (idl/aerodb.idl).
constexpr std::size_t kMaxContentBytes = 16777216;
}  // namespace

Inspection inspect(const Source& source) {
  Inspection e;
  std::error_code ec;
  if (!std::filesystem::exists(source.path, ec)) {
    e.missing = true;
    e.error = source.path.string() + ": no such file";
    return e;
  }
  e.mtime = std::filesystem::last_write_time(source.path, ec);
  e.size = std::filesystem::file_size(source.path, ec);
  try {
    std::ifstream in(source.path, std::ios::binary);
    if (!in) throw aero::AeroDbError(source.path.string(), "", "cannot open the file for reading");
    std::ostringstream text;
    text << in.rdbuf();
    Offer offer;
    offer.bytes = text.str();
    if (offer.bytes.size() > kMaxContentBytes)
      throw aero::AeroDbError(source.path.string(), "", std::to_string(offer.bytes.size()) +
                                                            " bytes is more than the bus carries (16 MiB)");
    const auto db = aero::parse_aerodb(offer.bytes, source.path.string());
    auto& a = offer.announcement;
    const auto& info = db.info();
    const std::string uri = "file://" + std::filesystem::absolute(source.path).lexically_normal().string();
    const std::string checksum = "sha256:" + aero::content_checksum(db);
    if (!fits(a.db_id(), info.id) || !fits(a.version(), info.version))
      throw aero::AeroDbError(source.path.string(), "", "database id or version too long to announce");
    a.db_id(info.id);
    a.version(info.version);
    a.format_version(static_cast<uint32_t>(aero::format_version_of(db)));
    a.checksum(checksum);
    a.uri(fits(a.uri(), uri) ? uri : "file://.../" + source.path.filename().string());
    a.size_bytes(offer.bytes.size());
    a.provenance(info.provenance.substr(0, 256));
    a.stamp_ns(now_ns());
    a.active(source.active);
    e.offer = std::move(offer);
  } catch (const aero::AeroDbError& err) {
    e.error = err.what();
  } catch (const std::exception& err) {
    e.error = source.path.string() + ": " + err.what();
  }
  return e;
}

bool changed_on_disk(const Source& source, const Inspection& seen) {
  std::error_code ec;
  if (!std::filesystem::exists(source.path, ec)) return !seen.missing;
  if (seen.missing) return true;
  const auto mtime = std::filesystem::last_write_time(source.path, ec);
  const auto size = std::filesystem::file_size(source.path, ec);
  return mtime != seen.mtime || size != seen.size;
}

msg::AeroDbContent content_of(const Offer& offer) {
  msg::AeroDbContent c;
  c.db_id(offer.announcement.db_id());
  c.version(offer.announcement.version());
  c.checksum(offer.announcement.checksum());
  c.format_version(offer.announcement.format_version());
  c.bytes().assign(offer.bytes.begin(), offer.bytes.end());
  return c;
}

}  // namespace vdt::aerodb_service
