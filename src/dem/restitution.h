#pragma once
// Coefficient of normal restitution of the damped contact laws as a function of the damping
// ratio zeta, for a contact that ends when the normal force returns to zero. The force is never
// tensile: once the dashpot would pull, the force is clamped to zero and stays there until the
// surfaces separate, so the rebound speed is the speed at the force zero.

namespace millopt::dem {

// Linear spring-dashpot (paper Eq. 1), closed form for the under-, critically and over-damped
// oscillator. zeta = 1 (paper Eq. 9) gives e = exp(-2) = 0.135.
double linear_restitution(double damping_ratio);

// Duration of a linear damped contact (until the force returns to zero) in units of
// 1/omega_0, omega_0 = sqrt(K/m*): pi for zeta = 0, 2 for zeta = 1 (paper Eq. 9).
double linear_contact_duration(double damping_ratio);

// Hertz spring with the dashpot 2 zeta sqrt(m* dF/d delta): the restitution is independent of
// the impact speed; integrated numerically once (RK4, 20000 steps per contact).
double hertz_restitution(double damping_ratio);

}  // namespace millopt::dem
