// Walks the field lists of msgs.hpp: CDR (XCDR1, the encapsulation ROS 2
// and rustdds use; Fast CDR 1.0 in DDS_CDR mode, alignment relative to the
// end of the 4-byte encapsulation header), one-line JSON, and "a.b.c=value"
// assignment. RosType<T> is the Fast DDS TopicDataType of a message.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace peer {

template <class T> struct is_vector : std::false_type {};
template <class T, class A> struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T> struct is_array : std::false_type {};
template <class T, size_t N> struct is_array<std::array<T, N>> : std::true_type {};

// ---------------------------------------------------------------- CDR

struct CdrOut {
    eprosima::fastcdr::Cdr& c;
    template <class T> void operator()(const char*, T& x) { put(x); }
    template <class T> void put(T& x) {
        if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
            c.serialize(x);
        } else if constexpr (is_vector<T>::value) {
            c.serialize(static_cast<uint32_t>(x.size()));
            for (size_t i = 0; i < x.size(); ++i) {
                typename T::value_type e = x[i];  // copy: vector<bool> has no references
                put(e);
            }
        } else if constexpr (is_array<T>::value) {
            for (auto& e : x) put(e);
        } else {
            x.fields(*this);
        }
    }
};

struct CdrIn {
    eprosima::fastcdr::Cdr& c;
    size_t remaining;  // bound on sequence lengths, so garbage cannot allocate gigabytes
    template <class T> void operator()(const char*, T& x) { get(x); }
    template <class T> void get(T& x) {
        if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
            c.deserialize(x);
        } else if constexpr (is_vector<T>::value) {
            uint32_t n = 0;
            c.deserialize(n);
            if (n > remaining) throw std::runtime_error("sequence length beyond the sample");
            x.clear();
            for (uint32_t i = 0; i < n; ++i) {
                typename T::value_type e{};
                get(e);
                x.push_back(std::move(e));
            }
        } else if constexpr (is_array<T>::value) {
            for (auto& e : x) get(e);
        } else {
            x.fields(*this);
        }
    }
};

// ---------------------------------------------------------------- JSON

inline std::string json_string(const std::string& s) {
    std::string o = "\"";
    for (unsigned char ch : s) {
        switch (ch) {
            case '"': o += "\\\""; break;
            case '\\': o += "\\\\"; break;
            case '\n': o += "\\n"; break;
            case '\r': o += "\\r"; break;
            case '\t': o += "\\t"; break;
            default:
                if (ch < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", ch);
                    o += buf;
                } else {
                    o += static_cast<char>(ch);
                }
        }
    }
    return o + "\"";
}

// Non-finite floats as the strings "inf", "-inf", "nan" (what
// scripts/ros2_inspect.py --json writes); finite ones with the fewest
// digits that read back as the same value (at most 9 for a float, 17 for
// a double): 0.1, not 0.10000000000000001.
template <class F> std::string json_float(F f) {
    if (std::isnan(f)) return "\"nan\"";
    if (std::isinf(f)) return f > 0 ? "\"inf\"" : "\"-inf\"";
    constexpr int max_digits = std::is_same_v<F, float> ? 9 : 17;
    char buf[40];
    for (int digits = 6; digits <= max_digits; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(f));
        F back;
        if constexpr (std::is_same_v<F, float>) back = std::strtof(buf, nullptr);
        else back = std::strtod(buf, nullptr);
        if (back == f) break;
    }
    return buf;
}

struct JsonOut {
    std::string out;
    bool first = true;
    template <class T> void operator()(const char* name, T& x) {
        if (!first) out += ',';
        first = false;
        out += json_string(name);
        out += ':';
        put(x);
    }
    template <class T> void put(T& x) {
        if constexpr (std::is_same_v<T, bool>) {
            out += x ? "true" : "false";
        } else if constexpr (std::is_floating_point_v<T>) {
            out += json_float(x);
        } else if constexpr (std::is_arithmetic_v<T>) {
            out += std::to_string(+x);  // + : uint8_t as a number
        } else if constexpr (std::is_same_v<T, std::string>) {
            out += json_string(x);
        } else if constexpr (is_vector<T>::value || is_array<T>::value) {
            out += '[';
            for (size_t i = 0; i < x.size(); ++i) {
                if (i) out += ',';
                typename T::value_type e = x[i];
                put(e);
            }
            out += ']';
        } else {
            JsonOut inner;
            x.fields(inner);
            out += '{' + inner.out + '}';
        }
    }
};

template <class T> std::string to_json(T& msg) {
    JsonOut j;
    j.put(msg);
    return j.out;
}

// ---------------------------------------------------------------- path=value

// Sets the primitive or string field at a dotted path ("twist.linear.x").
struct PathSet {
    std::string path;   // what is left of the path at this level
    std::string value;
    bool found = false;
    std::string error;

    template <class T> void operator()(const char* name, T& x) {
        if (found) return;
        std::string head = path, rest;
        auto dot = path.find('.');
        if (dot != std::string::npos) {
            head = path.substr(0, dot);
            rest = path.substr(dot + 1);
        }
        if (head != name) return;
        if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
            if (!rest.empty()) return;
            found = true;
            parse(x);
        } else if constexpr (is_vector<T>::value || is_array<T>::value) {
            (void)x;
        } else {
            if (rest.empty()) return;
            PathSet inner{rest, value, false, {}};
            x.fields(inner);
            found = inner.found;
            error = inner.error;
        }
    }

    template <class T> void parse(T& x) {
        char* end = nullptr;
        const char* s = value.c_str();
        if constexpr (std::is_same_v<T, std::string>) {
            x = value;
            return;
        } else if constexpr (std::is_same_v<T, bool>) {
            if (value == "true" || value == "1") x = true;
            else if (value == "false" || value == "0") x = false;
            else error = "not a bool: " + value;
            return;
        } else if constexpr (std::is_floating_point_v<T>) {
            x = static_cast<T>(std::strtod(s, &end));
        } else if constexpr (std::is_signed_v<T>) {
            x = static_cast<T>(std::strtoll(s, &end, 0));
        } else {
            x = static_cast<T>(std::strtoull(s, &end, 0));
        }
        if (end == s || *end != '\0') error = "not a number: " + value;
    }
};

// Empty string when set, else why not.
template <class T> std::string set_path(T& msg, const std::string& path, const std::string& value) {
    PathSet p{path, value, false, {}};
    msg.fields(p);
    if (!p.found) return "no primitive field " + path + " in " + T::ros_name;
    return p.error;
}

// ---------------------------------------------------------------- names

// "sensor_msgs/msg/Range" -> "sensor_msgs::msg::dds_::Range_", as
// rosidl_typesupport_fastrtps and ros2-client name DDS types.
inline std::string dds_type_name(const std::string& ros) {
    std::vector<std::string> parts;
    std::stringstream ss(ros);
    std::string p;
    while (std::getline(ss, p, '/')) parts.push_back(p);
    std::string out;
    for (size_t i = 0; i + 1 < parts.size(); ++i) out += parts[i] + "::";
    return out + "dds_::" + parts.back() + "_";
}

// The reverse: "sensor_msgs::msg::dds_::Range_" -> "sensor_msgs/msg/Range".
// Names that are not of that form come back unchanged.
inline std::string ros_type_name(const std::string& dds) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        auto pos = dds.find("::", start);
        parts.push_back(dds.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
        if (pos == std::string::npos) break;
        start = pos + 2;
    }
    if (parts.size() < 3 || parts[parts.size() - 2] != "dds_" || parts.back().empty() ||
        parts.back().back() != '_')
        return dds;
    std::string out;
    for (size_t i = 0; i + 2 < parts.size(); ++i) out += parts[i] + "/";
    std::string last = parts.back();
    return out + last.substr(0, last.size() - 1);
}

// ---------------------------------------------------------------- TopicDataType

template <class T> class RosType : public eprosima::fastdds::dds::TopicDataType {
public:
    RosType() {
        setName(dds_type_name(T::ros_name).c_str());
        // Unbounded types (strings, sequences): an initial size only; the
        // payload pools grow to getSerializedSizeProvider()'s answer.
        m_typeSize = 4 + 1024;
        m_isGetKeyDefined = false;
        // rmw_fastrtps does not send XTypes type objects either; peers
        // match on the type name.
        auto_fill_type_object(false);
        auto_fill_type_information(false);
    }

    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
        using eprosima::fastcdr::Cdr;
        eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->max_size);
        Cdr ser(fb, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
        payload->encapsulation = ser.endianness() == Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
        try {
            ser.serialize_encapsulation();
            CdrOut out{ser};
            out.put(*static_cast<T*>(data));
        } catch (const eprosima::fastcdr::exception::Exception&) {
            return false;
        }
        payload->length = static_cast<uint32_t>(ser.getSerializedDataLength());
        return true;
    }

    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        using eprosima::fastcdr::Cdr;
        eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->length);
        Cdr deser(fb, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
        T& msg = *static_cast<T*>(data);
        msg = T{};
        try {
            deser.read_encapsulation();
            payload->encapsulation = deser.endianness() == Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
            CdrIn in{deser, payload->length};
            in.get(msg);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "fastdds-peer: cannot decode a %s sample (%u bytes): %s\n",
                         T::ros_name, payload->length, e.what());
            return false;
        }
        return true;
    }

    std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
        return [data]() -> uint32_t {
            using eprosima::fastcdr::Cdr;
            eprosima::fastcdr::FastBuffer fb;  // internal, growing buffer
            Cdr ser(fb, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
            ser.serialize_encapsulation();
            CdrOut out{ser};
            out.put(*static_cast<T*>(data));
            return static_cast<uint32_t>(ser.getSerializedDataLength());
        };
    }

    void* createData() override { return new T(); }
    void deleteData(void* data) override { delete static_cast<T*>(data); }

    bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace peer
