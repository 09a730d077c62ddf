/**
 * Physical model parameters that are not skeleton geometry: solver settings, the muscle model
 * and the rest rule. Every value is documented in docs/model.md with its reason.
 */
import { STEP_SECONDS, TOTAL_MASS } from '../core/body';

/**
 * Peak mechanical power of a person jumping (W), Sayers et al. (1999), "Cross-validation of
 * three jump power equations", Med. Sci. Sports Exerc. 31:572-577: 60.7 × jump height (cm)
 * + 45.3 × body mass (kg) − 2055. For the model's mass and an average man's jump of 40 cm.
 */
export function sayersPeakPowerW(massKg: number, jumpHeightCm: number): number {
  return 60.7 * jumpHeightCm + 45.3 * massKg - 2055;
}

export const PHYSICS = {
  /** Fixed timestep (s). */
  dt: STEP_SECONDS,
  /**
   * Solver precision, chosen every step from what the body is doing (docs/model.md, "Solver"): in flight
   * (every collision shape more than airborneClearance m above the ground) a few iterations
   * keep the joints together; on the ground the feet need many internal PGS iterations, or the
   * body creeps (a 70 kg body on 1.1 kg feet converges slowly). Balancing (crouch and rise)
   * takes 24 substeps: at 16 two of 53 random standers' feet drifted 11 mm in a minute, at 24
   * none more than 1 cm. Standing still on the stance (the stand phase) needs the opposite:
   * few substeps of many iterations. A quiet body's feet creep by what each substep's iterations
   * leave unconverged (measured on 18 evolved standers over 60 s: 24 × 16 up to 23 mm, 6 × 128
   * up to 1.4 mm, 2 × 384 up to 0.4 mm, at about 1.6 times the cost of a 24 × 16 step). Only
   * while every body is slower than standingSpeed (m/s): a stander that topples at 4.5 m/s on 2
   * substeps pulled its joints 49 mm apart when it hit the ground (24 × 16: 39 mm at most).
   * A body with any part faster than impactSpeed (m/s), while the reflex drives or on the ground otherwise, is stepped as two half
   * steps (halfSteps), each with its own collision detection and half the substeps: a trunk that
   * hit the ground at 4-5 m/s stopped while the limbs joined to it went on for one step (joints
   * 74 mm apart, 75 mm at 64 × 32 in one step; 0 in two half steps).
   */
  solver: {
    airborneClearance: 0.05,
    airborne: { iterations: 8, pgsIterations: 2, halfSteps: 1 },
    contact: { iterations: 16, pgsIterations: 16, halfSteps: 1 },
    balancing: { iterations: 24, pgsIterations: 16, halfSteps: 1 },
    standing: { iterations: 2, pgsIterations: 384, halfSteps: 1 },
    standingSpeed: 0.3,
    impactSpeed: 2,
    contactImpact: { iterations: 8, pgsIterations: 16, halfSteps: 2 },
    balancingImpact: { iterations: 12, pgsIterations: 16, halfSteps: 2 },
  },
  /**
   * Rapier's normalised contact prediction distance (its default is 0.02): contacts are created
   * this far ahead, so that a foot landing at several m/s is caught before the legs are pressed
   * into the ground and the joints snap back with energy to spare (docs/model.md, "Solver").
   */
  predictionDistance: 0.1,
  /** m/s² */
  gravity: -9.81,
  /**
   * Static friction the solver does not hold (docs/model.md, "Solver"): standing quietly, about one
   * evolved stance in fifty crept one foot 0.16 mm/s under a load far inside friction (the same with
   * the feet's friction at 3), whatever the split of the standing solver's iterations. While the
   * body stands quietly (the stand phase, every body slower than solver.standingSpeed), a foot
   * with every sole corner within soleHeight (m) of the ground is locked where it is on the ground
   * plane (free to lift, tilt and turn): a quiet stance's feet load the ground far inside the
   * friction cone, so the lock does what Coulomb friction would. It goes the step anything moves
   * faster, the foot lifts, or an impulse is applied.
   */
  plantedFoot: { soleHeight: 0.01 },
  /** Coulomb friction coefficients of the ground and of the bones. */
  groundFriction: 1.0,
  boneFriction: 0.9,
  /**
   * The stiction spring of the brace and of relaxed joints: a force-based position motor towards
   * an anchor angle, stiffness holdStiffnessPerNm × T (N m/rad) for a hold of T N m, damping
   * holdDampingRatio × stiffness (N m s/rad). The anchor is dragged along once the joint is more
   * than T / stiffness (0.02 rad) from it, so a joint holds any pose against torques below T and
   * gives way, resisting with T, above it.
   */
  holdStiffnessPerNm: 50,
  holdDampingRatio: 0.05,
  /** The brace holds the current pose with this fraction of the joints' strength. */
  braceFraction: 0.5,
  /**
   * The get-up reflex starts (tuck phase) at the first step at which the body's weight is over a
   * foot on the ground: a sole within footContactHeight of the ground, the centre of the two hip
   * bones above reflexHipHeight (m) and the centre of mass within reflexSupportRadius (m),
   * horizontally, of the middle of the soles. Seated, the hip centre is 0.06 m high and the centre
   * of mass 0.4 m behind the feet: without a lift that carries the body over its feet the reflex
   * never starts.
   */
  reflexHipHeight: 0.2,
  reflexSupportRadius: 0.25,
  /** A sole corner within this height (m) of the ground is on it. */
  footContactHeight: 0.03,
  /** The rise needs the hip centre above this height (m): a body lying curled up does not rise. */
  riseMinHipHeight: 0.3,
  /**
   * Muscles that weaken with speed (docs/model.md, "Muscles"): Hill's hyperbola with curvature
   * a / F0 = hillCurvature (0.25, Hill 1938) and, per muscle group, the shortening speed ω_max
   * (rad/s) at which it makes no torque. The ω_max are this model's assumption, of the order of
   * the fastest joint speeds people reach unloaded (knee and elbow in a kick or throw, 15-25
   * rad/s); the trunk's is lower, as its muscles are long and slow. peakPowerW governs the sum of
   * the motors' power over the body (see sayersPeakPowerW).
   */
  muscle: {
    hillCurvature: 0.25,
    maxSpeed: { trunk: 8, neck: 10, shoulder: 14, elbow: 16, wrist: 16, hip: 12, knee: 16, ankle: 14 },
    peakPowerW: sayersPeakPowerW(TOTAL_MASS, 40),
  },
  /**
   * Balance while rising and standing: the error is the centre of mass led by velocityLead (s)
   * times its velocity, minus the middle of the soles, in the pelvis's heading frame (m). Gains
   * (rad per m of error) move the targets of the ankles (ankle strategy, sagittal and lateral),
   * of the hips sideways (the legs tilt as a parallelogram under a level pelvis) and of the hips
   * forward (hip strategy). Standing (once the rise is complete), the ankle's sagittal correction
   * is at most ankleSagittalMax (rad) either way: a correction the sole cannot carry tips the
   * foot onto its toes by about that angle (the heel lifting about 18 cm × it, the toes' reach
   * ahead of the ankle), and a body on its toes has no ankle strategy left. Uncapped, a 20 N s
   * push from behind lifted the heels 12-14 cm and felled one of four evolved standers (a
   * staggered stance 21 cm long); at 0.15 rad the heels lift 2.8 cm and all four recover (0.3
   * rad: 6.5 cm, all four). While rising, the corrections are not capped: capped at 0.15 or
   * 0.3 rad from the crouch on, two of the four fell before standing (measured with the physics
   * audit's push probe).
   */
  balance: { velocityLead: 0.4, ankleSagittal: 5, ankleSagittalMax: 0.15, ankleLateral: 4, hipLateral: 4, hipSagittal: -2 },
  /** Once the reflex has started, a hip centre below this height (m) means fallen: it ends. */
  fallenHipHeight: 0.25,
  /** Tone damping as a fraction of its stiffness (s). */
  toneDampingRatio: 0.1,
  /**
   * Rest rule (section 3, "fully static for 5 seconds"): a window opens with the pose of every
   * body; if any body moves more than restLinear (m) or turns more than restAngular (rad) from
   * where it was when the window opened, the window opens again from there. Resting restDuration
   * (s) in one window ends the evaluation.
   */
  restLinear: 0.01,
  restAngular: 0.02,
  restDuration: 5,
  /** Hard cap on simulated time of one evaluation (s); a skeleton still moving then is scored worst. */
  maxSimulatedSeconds: 24,
  /** Time the seated pose settles, braced, before the first evaluation (s). */
  settleSeconds: 4,
} as const;
