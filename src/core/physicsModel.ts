/**
 * Physical model parameters that are not skeleton geometry: solver settings, the muscle model
 * and the rest rule. Every value is documented in the README ("Physical model") with its reason.
 */
export const PHYSICS = {
  /** Fixed timestep (s). */
  dt: 1 / 60,
  /**
   * Solver iterations. Holding a 70 kg body on 1 kg feet needs about 16 × 4 to 16 × 8 PGS
   * iterations per 1/60 s; Rapier's default 4 × 1 holds nothing (README, "Why the model is
   * built this way").
   */
  solverIterations: 16,
  internalPgsIterations: 4,
  /** m/s² */
  gravity: -9.81,
  /** Coulomb friction coefficients of the ground and of the bones. */
  groundFriction: 1.0,
  boneFriction: 0.9,
  /**
   * Joint friction ("stiction spring"): a force-based position motor towards an anchor angle,
   * stiffness = frictionStiffnessPerNm × T (N m/rad), damping = frictionDampingRatio × stiffness
   * (N m s/rad), torque cap T (the joint's friction torque, N m). The anchor is dragged along
   * once the joint is more than T / stiffness (0.02 rad) away from it, so a joint holds any pose
   * against torques below T and slides, resisting with T, above it.
   */
  frictionStiffnessPerNm: 50,
  frictionDampingRatio: 0.05,
  /**
   * The get-up reflex starts (tuck phase) at the first step at which the body's weight is over
   * its feet: the centre of the two hip bones above reflexHipHeight (m) and the centre of mass
   * within reflexSupportRadius (m), horizontally, of the middle of the two feet. Seated, the hip
   * centre is 0.06 m high and the centre of mass 0.4 m behind the feet: without a lift that
   * carries the body over its feet the reflex never starts.
   */
  reflexHipHeight: 0.2,
  reflexSupportRadius: 0.25,
  /** The tuck lasts at least this long (s); the rise starts once both feet are down. */
  tuckMinSeconds: 0.3,
  /** Every sole corner within this height (m) of the ground counts as a foot on the ground. */
  footContactHeight: 0.03,
  /** The rise needs the hip centre above this height (m): a body lying curled up does not rise. */
  riseMinHipHeight: 0.3,
  /** The tone targets blend from the squat to the standing pose over this time (s, smoothstep). */
  riseSeconds: 2,
  /**
   * Balance feedback while rising and standing (ankle strategy): the ankle targets move by
   * balanceAnkleGain (rad per m) times the horizontal offset of the centre of mass from the
   * middle of the feet, led by balanceVelocityLead (s) times its horizontal velocity.
   */
  balanceAnkleGain: 4,
  balanceVelocityLead: 0.4,
  /** Once the reflex has started, a hip centre below this height (m) means fallen: it ends. */
  fallenHipHeight: 0.25,
  /** Tone damping as a fraction of its stiffness (s). */
  toneDampingRatio: 0.1,
  /** Rest rule: every body moves less than restLinear (m) and restAngular (rad) per restWindow (s). */
  restWindow: 0.25,
  restLinear: 0.003,
  restAngular: 0.01,
  /** Simulated time at rest that ends an evaluation (s), section 3: "fully static for 5 seconds". */
  restDuration: 5,
  /** Hard cap on simulated time of one evaluation (s); a skeleton still moving then is scored worst. */
  maxSimulatedSeconds: 24,
  /** Time the seated pose settles, with friction only, before the first evaluation (s). */
  settleSeconds: 4,
} as const;

