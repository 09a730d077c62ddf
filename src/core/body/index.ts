/**
 * The body: the paper's skeleton (Table 1, Fig. 2) as data, its joints and strength, poses and
 * kinematics, the stored intro motion, the genome of impulses (Eq. 1), the fitness Ψ (Eqs. 2-4)
 * and recorded motion. Pure: the same code runs in Node, the physics worker and the page.
 */
export * from './bones';
export * from './fitness';
export * from './frames';
export * from './genome';
export * from './intro';
export * from './joints';
export * from './kinematics';
export * from './math';
export * from './motion';
export * from './phases';
export * from './poses';
export * from './posture';
