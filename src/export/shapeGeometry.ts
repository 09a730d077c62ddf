/** three.js geometry of a bone's collision shape, in the frame of the point `origin` (m). */
import * as THREE from 'three';
import type { BoneShape, Vec3 } from '../core/body';
import { sub } from '../core/body';

/** How finely curved shapes are divided into triangles. */
export interface ShapeDetail {
  /** A capsule's segments along each hemispherical cap, and around its axis. */
  readonly capSegments: number;
  readonly radialSegments: number;
  /** A sphere's segments around its vertical axis and from pole to pole. */
  readonly sphereWidthSegments: number;
  readonly sphereHeightSegments: number;
}

/**
 * The detail of the exported glTF: a file an animator may look at from close up (180
 * triangles a capsule, 520 the head's sphere).
 */
export const EXPORT_DETAIL: ShapeDetail = { capSegments: 4, radialSegments: 10, sphereWidthSegments: 20, sphereHeightSegments: 14 };

/** `capsuleRadiusScale` thins capsules for display (the view draws limbs a little slimmer). */
export function shapeGeometry(
  s: BoneShape,
  origin: Vec3,
  capsuleRadiusScale = 1,
  detail: ShapeDetail = EXPORT_DETAIL,
): THREE.BufferGeometry {
  let g: THREE.BufferGeometry;
  if (s.kind === 'capsule') {
    const axis = sub(s.to, s.from);
    const length = Math.hypot(axis[0], axis[1], axis[2]);
    g = new THREE.CapsuleGeometry(s.radius * capsuleRadiusScale, length, detail.capSegments, detail.radialSegments);
    g.applyQuaternion(new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), new THREE.Vector3(...axis).normalize()));
    g.translate((s.from[0] + s.to[0]) / 2 - origin[0], (s.from[1] + s.to[1]) / 2 - origin[1], (s.from[2] + s.to[2]) / 2 - origin[2]);
  } else if (s.kind === 'sphere') {
    g = new THREE.SphereGeometry(s.radius, detail.sphereWidthSegments, detail.sphereHeightSegments);
    g.translate(s.center[0] - origin[0], s.center[1] - origin[1], s.center[2] - origin[2]);
  } else {
    g = new THREE.BoxGeometry(s.halfExtents[0] * 2, s.halfExtents[1] * 2, s.halfExtents[2] * 2);
    g.translate(s.center[0] - origin[0], s.center[1] - origin[1], s.center[2] - origin[2]);
  }
  return g;
}
