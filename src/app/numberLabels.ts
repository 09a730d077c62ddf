/**
 * The skeletons' numbers (1..count) under their seats, always facing the camera, as one mesh.
 */
import * as THREE from 'three';

/** Size (m) of one skeleton number on screen: it always faces the camera. */
const LABEL_WIDTH = 0.5;
export const LABEL_HEIGHT = 0.25;
const LABEL_CELL = { width: 128, height: 64, columns: 8 };

/**
 * The numbers 1..count under the skeletons as one draw call: every number is a cell of one
 * canvas texture, and each label is a quad that the vertex shader turns to face the camera
 * (a sprite per number would cost a draw call each).
 */
export function numberLabels(positions: readonly THREE.Vector3[]): THREE.Mesh {
  const count = positions.length;
  const rows = Math.ceil(count / LABEL_CELL.columns);
  const canvas = document.createElement('canvas');
  canvas.width = LABEL_CELL.width * LABEL_CELL.columns;
  canvas.height = LABEL_CELL.height * rows;
  const ctx = canvas.getContext('2d')!;
  ctx.fillStyle = '#1d2733';
  ctx.font = 'bold 44px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  const center = new Float32Array(count * 4 * 3);
  const corner = new Float32Array(count * 4 * 2);
  const uv = new Float32Array(count * 4 * 2);
  const index: number[] = [];
  const corners = [-1, -1, 1, -1, 1, 1, -1, 1];
  positions.forEach((p, i) => {
    const col = i % LABEL_CELL.columns;
    const row = Math.floor(i / LABEL_CELL.columns);
    ctx.fillText(String(i + 1), (col + 0.5) * LABEL_CELL.width, row * LABEL_CELL.height + 34);
    const u0 = col / LABEL_CELL.columns;
    const u1 = (col + 1) / LABEL_CELL.columns;
    // Canvas rows run down, texture v up (flipY).
    const v1 = 1 - row / rows;
    const v0 = 1 - (row + 1) / rows;
    for (let k = 0; k < 4; k++) {
      center.set([p.x, p.y, p.z], (i * 4 + k) * 3);
      corner.set([corners[2 * k]!, corners[2 * k + 1]!], (i * 4 + k) * 2);
      uv.set([corners[2 * k]! < 0 ? u0 : u1, corners[2 * k + 1]! < 0 ? v0 : v1], (i * 4 + k) * 2);
    }
    index.push(i * 4, i * 4 + 1, i * 4 + 2, i * 4, i * 4 + 2, i * 4 + 3);
  });
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(center, 3));
  geometry.setAttribute('corner', new THREE.BufferAttribute(corner, 2));
  geometry.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
  geometry.setIndex(index);
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  const material = new THREE.ShaderMaterial({
    uniforms: { map: { value: texture }, halfSize: { value: new THREE.Vector2(LABEL_WIDTH / 2, LABEL_HEIGHT / 2) } },
    vertexShader: `
      attribute vec2 corner;
      uniform vec2 halfSize;
      varying vec2 vUv;
      void main() {
        vUv = uv;
        vec4 mv = modelViewMatrix * vec4(position, 1.0);
        mv.xy += corner * halfSize;
        gl_Position = projectionMatrix * mv;
      }`,
    fragmentShader: `
      uniform sampler2D map;
      varying vec2 vUv;
      void main() {
        vec4 c = texture2D(map, vUv);
        if (c.a < 0.05) discard;
        gl_FragColor = c;
        #include <colorspace_fragment>
      }`,
    transparent: true,
    depthWrite: false,
    // Drawn over the skeletons in front: the numbers of back rows stay readable.
    depthTest: false,
  });
  const mesh = new THREE.Mesh(geometry, material);
  mesh.frustumCulled = false;
  mesh.renderOrder = 1;
  return mesh;
}

/** Frees what numberLabels made: its geometry, material and texture. */
export function disposeNumberLabels(mesh: THREE.Mesh): void {
  const material = mesh.material as THREE.ShaderMaterial;
  mesh.geometry.dispose();
  (material.uniforms.map!.value as THREE.Texture).dispose();
  material.dispose();
}
