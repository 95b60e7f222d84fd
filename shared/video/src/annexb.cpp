#include "clickgo/video/annexb.hpp"

namespace clickgo::video::annexb {
namespace {

/// Index of the first byte of the next 00 00 01 at or after from; size if none.
std::size_t findStartCode(const std::uint8_t* data, std::size_t size, std::size_t from) {
  std::size_t i = from;
  while (i + 2 < size) {
    if (data[i + 2] > 1) {
      i += 3;
    } else if (data[i + 2] == 1 && data[i + 1] == 0 && data[i] == 0) {
      return i;
    } else {
      ++i;
    }
  }
  return size;
}

}  // namespace

std::vector<NalUnit> splitNalUnits(const std::uint8_t* data, std::size_t size) {
  std::vector<NalUnit> units;
  if (data == nullptr || size < 3) {
    return units;
  }
  std::size_t code = findStartCode(data, size, 0);
  while (code < size) {
    const std::size_t begin = code + 3;
    const std::size_t next = findStartCode(data, size, begin);
    std::size_t end = next;
    while (end > begin && data[end - 1] == 0) {
      --end;  // trailing_zero_8bits, or the zero_byte of the next 4-byte start code
    }
    if (end > begin) {
      NalUnit u;
      u.type = data[begin] & 0x1f;
      u.ref_idc = (data[begin] >> 5) & 0x03;
      u.forbidden_bit = (data[begin] & 0x80) != 0;
      u.offset = begin;
      u.size = end - begin;
      u.start_code_size = (code > 0 && data[code - 1] == 0) ? 4 : 3;
      units.push_back(u);
    }
    code = next;
  }
  return units;
}

bool startsWithStartCode(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr) {
    return false;
  }
  if (size >= 3 && data[0] == 0 && data[1] == 0 && data[2] == 1) {
    return true;
  }
  return size >= 4 && data[0] == 0 && data[1] == 0 && data[2] == 0 && data[3] == 1;
}

bool isVcl(int nal_type) {
  return nal_type >= 1 && nal_type <= 5;
}

std::string nalTypeName(int nal_type) {
  switch (nal_type) {
    case kNalSlice:
      return "slice";  // non-IDR
    case kNalIdr:
      return "IDR";
    case kNalSei:
      return "SEI";
    case kNalSps:
      return "SPS";
    case kNalPps:
      return "PPS";
    case kNalAud:
      return "AUD";
    case kNalFiller:
      return "filler";
    default:
      return "type " + std::to_string(nal_type);
  }
}

bool isIdr(const std::uint8_t* data, std::size_t size) {
  for (const NalUnit& u : splitNalUnits(data, size)) {
    if (u.type == kNalIdr) {
      return true;
    }
  }
  return false;
}

bool hasSpsPps(const std::uint8_t* data, std::size_t size) {
  bool sps = false;
  bool pps = false;
  for (const NalUnit& u : splitNalUnits(data, size)) {
    if (isVcl(u.type)) {
      break;
    }
    sps = sps || u.type == kNalSps;
    pps = pps || u.type == kNalPps;
  }
  return sps && pps;
}

std::string checkAccessUnit(const std::uint8_t* data, std::size_t size) {
  if (!startsWithStartCode(data, size)) {
    return "does not begin with a start code";
  }
  const std::vector<NalUnit> units = splitNalUnits(data, size);
  bool sps = false;
  bool pps = false;
  int idr_slices = 0;
  int other_slices = 0;
  for (std::size_t i = 0; i < units.size(); ++i) {
    const NalUnit& u = units[i];
    const std::string where = "NAL unit " + std::to_string(i) + " (" + nalTypeName(u.type) + ")";
    if (u.forbidden_bit) {
      return where + " has forbidden_zero_bit set";
    }
    if (isVcl(u.type)) {
      if (u.type == kNalIdr) {
        if (!sps || !pps) {
          return where + ": an IDR slice without SPS and PPS before it";
        }
        ++idr_slices;
      } else if (u.type == kNalSlice) {
        ++other_slices;
      } else {
        return where + ": data-partitioned slices are not baseline";
      }
    } else if (u.type == kNalSps || u.type == kNalPps || u.type == kNalSei || u.type == kNalAud) {
      if (idr_slices + other_slices > 0) {
        return where + " after a slice (a new access unit?)";
      }
      sps = sps || u.type == kNalSps;
      pps = pps || u.type == kNalPps;
    } else if (u.type != kNalFiller) {
      return where + " is not expected in an access unit";
    }
  }
  if (idr_slices + other_slices == 0) {
    return "no slice";
  }
  if (idr_slices > 0 && other_slices > 0) {
    return "IDR and non-IDR slices in one access unit";
  }
  return "";
}

std::string describe(const std::uint8_t* data, std::size_t size) {
  std::string out;
  for (const NalUnit& u : splitNalUnits(data, size)) {
    if (!out.empty()) {
      out += ' ';
    }
    out += nalTypeName(u.type);
  }
  return out;
}

}  // namespace clickgo::video::annexb
