float32[] joints
float32[] rate_limits
