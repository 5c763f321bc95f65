// The ROS 2 (Jazzy) message types the Fast DDS test peer speaks, written by
// hand from their .msg / .srv definitions (msgs/msg/*.msg, msgs/ros2/*, and
// rcl_interfaces). Each struct lists its fields once, in wire order, in
// `fields(v)`; the CDR, JSON and "path=value" code in cdr.hpp walks that
// list, so the field order here *is* the wire layout.
//
// Only key-less types: every ROS 2 topic type is key-less.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace peer {

// builtin_interfaces/msg/Time
struct Time {
    static constexpr const char* ros_name = "builtin_interfaces/msg/Time";
    int32_t sec = 0;
    uint32_t nanosec = 0;
    template <class V> void fields(V& v) {
        v("sec", sec);
        v("nanosec", nanosec);
    }
};

// std_msgs/msg/Header
struct Header {
    static constexpr const char* ros_name = "std_msgs/msg/Header";
    Time stamp;
    std::string frame_id;
    template <class V> void fields(V& v) {
        v("stamp", stamp);
        v("frame_id", frame_id);
    }
};

// sensor_msgs/msg/Range, Jazzy layout (with the trailing variance that
// Humble lacks).
struct Range {
    static constexpr const char* ros_name = "sensor_msgs/msg/Range";
    Header header;
    uint8_t radiation_type = 0;  // ULTRASOUND = 0, INFRARED = 1
    float field_of_view = 0;
    float min_range = 0;
    float max_range = 0;
    float range = 0;
    float variance = 0;
    template <class V> void fields(V& v) {
        v("header", header);
        v("radiation_type", radiation_type);
        v("field_of_view", field_of_view);
        v("min_range", min_range);
        v("max_range", max_range);
        v("range", range);
        v("variance", variance);
    }
};

// std_msgs/msg/ColorRGBA
struct ColorRGBA {
    static constexpr const char* ros_name = "std_msgs/msg/ColorRGBA";
    float r = 0, g = 0, b = 0, a = 0;
    template <class V> void fields(V& v) {
        v("r", r);
        v("g", g);
        v("b", b);
        v("a", a);
    }
};

// snn_nav_msgs/msg/ColourReading (msgs/msg/ColourReading.msg)
struct ColourReading {
    static constexpr const char* ros_name = "snn_nav_msgs/msg/ColourReading";
    Header header;
    ColorRGBA colour;
    float intensity = 0;
    float field_of_view = 0;
    float min_range = 0;
    float max_range = 0;
    template <class V> void fields(V& v) {
        v("header", header);
        v("colour", colour);
        v("intensity", intensity);
        v("field_of_view", field_of_view);
        v("min_range", min_range);
        v("max_range", max_range);
    }
};

// geometry_msgs/msg/Vector3
struct Vector3 {
    static constexpr const char* ros_name = "geometry_msgs/msg/Vector3";
    double x = 0, y = 0, z = 0;
    template <class V> void fields(V& v) {
        v("x", x);
        v("y", y);
        v("z", z);
    }
};

// geometry_msgs/msg/Point
struct Point {
    static constexpr const char* ros_name = "geometry_msgs/msg/Point";
    double x = 0, y = 0, z = 0;
    template <class V> void fields(V& v) {
        v("x", x);
        v("y", y);
        v("z", z);
    }
};

// geometry_msgs/msg/Quaternion (ROS default: the identity, w = 1)
struct Quaternion {
    static constexpr const char* ros_name = "geometry_msgs/msg/Quaternion";
    double x = 0, y = 0, z = 0, w = 1;
    template <class V> void fields(V& v) {
        v("x", x);
        v("y", y);
        v("z", z);
        v("w", w);
    }
};

// geometry_msgs/msg/Pose
struct Pose {
    static constexpr const char* ros_name = "geometry_msgs/msg/Pose";
    Point position;
    Quaternion orientation;
    template <class V> void fields(V& v) {
        v("position", position);
        v("orientation", orientation);
    }
};

// geometry_msgs/msg/PoseWithCovariance
struct PoseWithCovariance {
    static constexpr const char* ros_name = "geometry_msgs/msg/PoseWithCovariance";
    Pose pose;
    std::array<double, 36> covariance{};
    template <class V> void fields(V& v) {
        v("pose", pose);
        v("covariance", covariance);
    }
};

// geometry_msgs/msg/Twist
struct Twist {
    static constexpr const char* ros_name = "geometry_msgs/msg/Twist";
    Vector3 linear;
    Vector3 angular;
    template <class V> void fields(V& v) {
        v("linear", linear);
        v("angular", angular);
    }
};

// geometry_msgs/msg/TwistWithCovariance
struct TwistWithCovariance {
    static constexpr const char* ros_name = "geometry_msgs/msg/TwistWithCovariance";
    Twist twist;
    std::array<double, 36> covariance{};
    template <class V> void fields(V& v) {
        v("twist", twist);
        v("covariance", covariance);
    }
};

// geometry_msgs/msg/TwistStamped
struct TwistStamped {
    static constexpr const char* ros_name = "geometry_msgs/msg/TwistStamped";
    Header header;
    Twist twist;
    template <class V> void fields(V& v) {
        v("header", header);
        v("twist", twist);
    }
};

// nav_msgs/msg/Odometry
struct Odometry {
    static constexpr const char* ros_name = "nav_msgs/msg/Odometry";
    Header header;
    std::string child_frame_id;
    PoseWithCovariance pose;
    TwistWithCovariance twist;
    template <class V> void fields(V& v) {
        v("header", header);
        v("child_frame_id", child_frame_id);
        v("pose", pose);
        v("twist", twist);
    }
};

// rcl_interfaces/msg/Log (what /rosout carries)
struct Log {
    static constexpr const char* ros_name = "rcl_interfaces/msg/Log";
    Time stamp;
    uint8_t level = 0;  // DEBUG 10, INFO 20, WARN 30, ERROR 40, FATAL 50
    std::string name;
    std::string msg;
    std::string file;
    std::string function;
    uint32_t line = 0;
    template <class V> void fields(V& v) {
        v("stamp", stamp);
        v("level", level);
        v("name", name);
        v("msg", msg);
        v("file", file);
        v("function", function);
        v("line", line);
    }
};

// rcl_interfaces/msg/ParameterType constants
enum ParameterType : uint8_t {
    PARAMETER_NOT_SET = 0,
    PARAMETER_BOOL = 1,
    PARAMETER_INTEGER = 2,
    PARAMETER_DOUBLE = 3,
    PARAMETER_STRING = 4,
    PARAMETER_BYTE_ARRAY = 5,
    PARAMETER_BOOL_ARRAY = 6,
    PARAMETER_INTEGER_ARRAY = 7,
    PARAMETER_DOUBLE_ARRAY = 8,
    PARAMETER_STRING_ARRAY = 9,
};

// rcl_interfaces/msg/ParameterValue
struct ParameterValue {
    static constexpr const char* ros_name = "rcl_interfaces/msg/ParameterValue";
    uint8_t type = PARAMETER_NOT_SET;
    bool bool_value = false;
    int64_t integer_value = 0;
    double double_value = 0;
    std::string string_value;
    std::vector<uint8_t> byte_array_value;
    std::vector<bool> bool_array_value;
    std::vector<int64_t> integer_array_value;
    std::vector<double> double_array_value;
    std::vector<std::string> string_array_value;
    template <class V> void fields(V& v) {
        v("type", type);
        v("bool_value", bool_value);
        v("integer_value", integer_value);
        v("double_value", double_value);
        v("string_value", string_value);
        v("byte_array_value", byte_array_value);
        v("bool_array_value", bool_array_value);
        v("integer_array_value", integer_array_value);
        v("double_array_value", double_array_value);
        v("string_array_value", string_array_value);
    }
};

// rcl_interfaces/msg/Parameter
struct Parameter {
    static constexpr const char* ros_name = "rcl_interfaces/msg/Parameter";
    std::string name;
    ParameterValue value;
    template <class V> void fields(V& v) {
        v("name", name);
        v("value", value);
    }
};

// rcl_interfaces/msg/SetParametersResult
struct SetParametersResult {
    static constexpr const char* ros_name = "rcl_interfaces/msg/SetParametersResult";
    bool successful = false;
    std::string reason;
    template <class V> void fields(V& v) {
        v("successful", successful);
        v("reason", reason);
    }
};

// rcl_interfaces/msg/ListParametersResult
struct ListParametersResult {
    static constexpr const char* ros_name = "rcl_interfaces/msg/ListParametersResult";
    std::vector<std::string> names;
    std::vector<std::string> prefixes;
    template <class V> void fields(V& v) {
        v("names", names);
        v("prefixes", prefixes);
    }
};

// rcl_interfaces/srv/ListParameters
struct ListParameters_Request {
    static constexpr const char* ros_name = "rcl_interfaces/srv/ListParameters_Request";
    std::vector<std::string> prefixes;
    uint64_t depth = 0;  // DEPTH_RECURSIVE = 0
    template <class V> void fields(V& v) {
        v("prefixes", prefixes);
        v("depth", depth);
    }
};
struct ListParameters_Response {
    static constexpr const char* ros_name = "rcl_interfaces/srv/ListParameters_Response";
    ListParametersResult result;
    template <class V> void fields(V& v) { v("result", result); }
};

// rcl_interfaces/srv/GetParameters
struct GetParameters_Request {
    static constexpr const char* ros_name = "rcl_interfaces/srv/GetParameters_Request";
    std::vector<std::string> names;
    template <class V> void fields(V& v) { v("names", names); }
};
struct GetParameters_Response {
    static constexpr const char* ros_name = "rcl_interfaces/srv/GetParameters_Response";
    std::vector<ParameterValue> values;
    template <class V> void fields(V& v) { v("values", values); }
};

// rcl_interfaces/srv/SetParameters
struct SetParameters_Request {
    static constexpr const char* ros_name = "rcl_interfaces/srv/SetParameters_Request";
    std::vector<Parameter> parameters;
    template <class V> void fields(V& v) { v("parameters", parameters); }
};
struct SetParameters_Response {
    static constexpr const char* ros_name = "rcl_interfaces/srv/SetParameters_Response";
    std::vector<SetParametersResult> results;
    template <class V> void fields(V& v) { v("results", results); }
};

}  // namespace peer
