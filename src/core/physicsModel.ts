/**
 * Physical model parameters that are not skeleton geometry: solver settings, the muscle model
 * and the rest rule. Every value is documented in the README ("Physical model").
 */
export const PHYSICS = {
  /** Fixed timestep (s). */
  dt: 1 / 60,
  /**
   * Solver iterations. Holding a 70 kg body on 1 kg feet needs about 16 × 4 to 16 × 8 PGS
   * iterations per 1/60 s (design notes); Rapier's default 4 × 1 holds nothing.
   */
  solverIterations: 16,
  internalPgsIterations: 4,
  gravity: -9.81,
  /** Coulomb friction coefficients. */
  groundFriction: 1.0,
  boneFriction: 0.9,
  /**
   * Joint friction ("stiction spring"): a force-based position motor towards an anchor angle,
   * stiffness = frictionStiffnessPerNm × T, damping = frictionDampingRatio × stiffness, torque cap T.
   * The anchor is dragged along once the joint is more than T / stiffness away from it, so a
   * joint holds any pose against torques below T and slides (with torque T) above it.
   */
  frictionStiffnessPerNm: 50,
  frictionDampingRatio: 0.05,
  /**
   * Postural muscle tone (the get-up reflex) engages, and stays engaged, at the first step at
   * which the body's weight is over its feet: every sole corner within toneFootContactHeight (m)
   * of the ground, the centre of the two hip bones above toneEngageHipHeight (m) and within
   * toneSupportRadius (m), horizontally, of the mid-ankle point. Seated, the hips are 0.06 m
   * high and 0.55 m behind the feet, so the reflex never fires without a lift.
   */
  toneEngageHipHeight: Number(process.env.TONE_HIP ?? 0.2),
  toneFootContactHeight: 0.03,
  /** The tuck lasts at least this long (s), then the rise starts once both feet are down. */
  tuckMinSeconds: Number(process.env.TUCK ?? 0.3),
  /** The rise needs the hip centre above this height (m): a body lying curled up does not rise. */
  riseMinHipHeight: 0.3,
  /** The tone targets blend from the squat to the standing pose over this time (s, smoothstep). */
  riseSeconds: Number(process.env.RISE ?? 1.0),
  toneSupportRadius: Number(process.env.TONE_R ?? 0.15),
  /** Tone damping as a fraction of its stiffness (s). */
  toneDampingRatio: 0.1,
  /** Rest rule: every body moves less than restLinear (m) and restAngular (rad) per restWindow (s). */
  restWindow: 0.25,
  restLinear: 0.0015,
  restAngular: 0.01,
  /** Simulated time at rest that ends an evaluation (s), section 3: "fully static for 5 seconds". */
  restDuration: 5,
  /** Hard cap on simulated time of one evaluation (s); a skeleton still moving then is scored worst. */
  maxSimulatedSeconds: 24,
  /** Time the seated pose settles, with friction only, before the first evaluation (s). */
  settleSeconds: 1,
} as const;

export type PhysicsModel = typeof PHYSICS;
