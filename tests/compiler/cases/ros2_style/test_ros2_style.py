"""A ROS 2 (rosidl-generated style) IDL file compiles: nested modules, @verbatim, typedef'd
arrays, @default with a space before the parenthesis, bounded strings and sequences."""


def test_ros2_message(case):
    compiled = case("ros2_style")
    module = compiled.module
    state = module.BatteryState()
    assert state.covariance == [0.0] * 9 and state.header.stamp.nanosec == 0
    assert module.POWER_SUPPLY_STATUS_CHARGING == 1
    assert module.SetCameraInfo_Response(success=True).success is True
    assert "from builtin_interfaces.msg.Time import Time" in compiled.source
    assert compiled.warnings() == []
