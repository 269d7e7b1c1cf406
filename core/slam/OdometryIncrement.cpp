#include "OdometryIncrement.h"

#include <numbers>

namespace cairn::slam {

double EncoderCalibration::metresPerPulse() const
{
    return std::numbers::pi * wheelDiameter / (gearRatio * pulsesPerRevolution);
}

WheelSpeeds wheelSpeedsForCommand(double v, double omega, double wheelBase)
{
    return {v - omega * wheelBase / 2.0, v + omega * wheelBase / 2.0};
}

OdometryIncrement OdometryIncrement::fromVelocity(double v, double omega, double dt)
{
    return {v * dt, omega * dt, dt};
}

OdometryIncrement OdometryIncrement::fromPoseIncrement(double distance, double heading, double dt)
{
    return {distance, heading, dt};
}

OdometryIncrement OdometryIncrement::fromEncoderTicks(long leftTicks, long rightTicks,
                                                      const EncoderCalibration &c, double dt)
{
    const double cm = c.metresPerPulse();
    const double dUL = c.leftFactor * cm * static_cast<double>(leftTicks);
    const double dUR = c.rightFactor * cm * static_cast<double>(rightTicks);
    return {(dUR + dUL) / 2.0, (dUR - dUL) / (c.wheelBaseFactor * c.wheelBase), dt};
}

} // namespace cairn::slam
