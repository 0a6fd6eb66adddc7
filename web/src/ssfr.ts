// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Screen-space fluid rendering (van der Laan, Green and Sainz 2009, "Screen space fluid rendering
// with curvature flow"), for the fluid page: the particles as sphere impostors into a float depth
// target (the nearest surface per pixel, in linear eye depth) and, additively, their thickness into a
// second target; the depth smoothed by a bilateral filter (or the narrow-range filter of Truong and
// Yuksel 2018, which clamps samples far in depth to a narrow band around the centre instead of
// weighting them down, so edges keep their silhouette without a step); normals rebuilt from the
// smoothed depth; and a shading pass: Schlick's Fresnel mixes a reflected environment map (three.js's
// RoomEnvironment rendered once into a cube map, or a sky gradient) with the scene behind
// the liquid, refracted by the normal and absorbed by the thickness (Beer-Lambert), plus a specular
// highlight. The scene itself is drawn first into a target whose depth hides particles behind solids.
import * as THREE from 'three';
import { RoomEnvironment } from 'three/examples/jsm/environments/RoomEnvironment.js';

export type DepthFilter = 'bilateral' | 'narrow-range' | 'none';
/** What the liquid reflects: a lit room (three.js's RoomEnvironment as a cube map) or a sky gradient. */
export type Reflection = 'room' | 'sky';

export interface LiquidLook {
  filter: DepthFilter;
  /** Filter passes (each a horizontal and a vertical sweep). */
  iterations: number;
  /** The filter's radius in particle radii (in world space, projected per pixel). */
  filterRadius: number;
  /** Beer-Lambert absorption per metre of liquid, red, green, blue. */
  absorption: [number, number, number];
  /** How far the normal shifts what is seen through the liquid, in uv per metre of thickness. */
  refraction: number;
  reflection: Reflection;
}

/** The passes' times, ms, measured with a finish() after each (only when asked: finish stalls). */
export interface PassTimes {
  scene: number;
  depth: number;
  thickness: number;
  smoothing: number;
  shading: number;
}

const quadVertex = /* glsl */ `
  in vec3 position;
  out vec2 vUv;
  void main() {
    vUv = position.xy * 0.5 + 0.5;
    gl_Position = vec4(position.xy, 0.0, 1.0);
  }`;

// The impostors: a camera-facing square per particle, its fragments on the sphere's front half.
const impostorVertex = /* glsl */ `
  in vec3 position;
  in float position_x, position_y, position_z;
  uniform mat4 modelViewMatrix, projectionMatrix;
  uniform float radius;
  out vec2 vCorner;
  out vec3 vCentre;
  void main() {
    vCorner = position.xy;
    vCentre = (modelViewMatrix * vec4(position_x, position_y, position_z, 1.0)).xyz;
    // The square is pushed to the sphere's front so that nothing of the sphere is clipped by it.
    vec3 corner = vCentre + vec3(position.xy * radius, radius);
    gl_Position = projectionMatrix * vec4(corner, 1.0);
  }`;

const impostorFragment = /* glsl */ `
  precision highp float;
  in vec2 vCorner;
  in vec3 vCentre;
  uniform mat4 projectionMatrix;
  uniform float radius;
  uniform sampler2D sceneDepth;
  uniform vec2 resolution;
  uniform int mode;  // 0: depth, 1: thickness
  out vec4 outColor;
  void main() {
    float r2 = dot(vCorner, vCorner);
    if (r2 > 1.0) discard;
    float nz = sqrt(1.0 - r2);
    vec3 p = vCentre + vec3(vCorner, nz) * radius;
    vec4 clip = projectionMatrix * vec4(p, 1.0);
    float ndcDepth = clip.z / clip.w * 0.5 + 0.5;
    if (ndcDepth > texture(sceneDepth, gl_FragCoord.xy / resolution).r) discard;  // behind a solid
    gl_FragDepth = ndcDepth;
    outColor = mode == 0 ? vec4(-p.z, 0.0, 0.0, 1.0) : vec4(2.0 * nz * radius / 8.0, 0.0, 0.0, 1.0);
  }`;

const smoothFragment = /* glsl */ `
  precision highp float;
  in vec2 vUv;
  uniform sampler2D depth;
  uniform vec2 sweep;        // one pixel along the sweep, in uv
  uniform float pixelsPerMetre, radius, filterRadius, maxPixels;
  uniform int narrowRange;
  out vec4 outColor;
  void main() {
    float d0 = texture(depth, vUv).r;
    if (d0 <= 0.0) { outColor = vec4(0.0); return; }
    // The kernel's radius: filterRadius particle radii projected at this depth, in pixels.
    float px = min(maxPixels, filterRadius * radius * pixelsPerMetre / d0);
    if (px < 1.0) { outColor = vec4(d0, 0.0, 0.0, 1.0); return; }
    float sigmaS = px / 2.0, sigmaR = 2.0 * radius, band = 3.0 * radius;
    float sum = 0.0, weights = 0.0;
    for (int i = -12; i <= 12; ++i) {
      float offset = float(i) * px / 12.0;
      float d = texture(depth, vUv + sweep * offset).r;
      if (d <= 0.0) continue;  // background: no liquid to average
      if (narrowRange == 1) {
        // Truong and Yuksel: a sample behind the band is moved onto it (the far surface of a drop
        // does not pull the near one back); one in front of it is left out (an occluder's edge).
        if (d < d0 - band) continue;
        d = min(d, d0 + band);
      }
      float w = exp(-offset * offset / (2.0 * sigmaS * sigmaS));
      if (narrowRange == 0) w *= exp(-(d - d0) * (d - d0) / (2.0 * sigmaR * sigmaR));
      sum += w * d;
      weights += w;
    }
    outColor = vec4(sum / max(weights, 1e-6), 0.0, 0.0, 1.0);
  }`;

const shadeFragment = /* glsl */ `
  precision highp float;
  in vec2 vUv;
  uniform sampler2D depth, thickness, sceneColour;
  uniform samplerCube environment;
  uniform int useEnvironment;
  uniform vec2 texel;
  uniform float tanHalfFov, aspect, refraction;
  uniform vec3 absorption, waterColour, lightDir;  // lightDir: towards the light, in view space
  uniform mat3 viewToWorld;
  out vec4 outColor;
  vec3 viewPosition(vec2 uv, float d) {
    vec2 ndc = uv * 2.0 - 1.0;
    return vec3(ndc.x * tanHalfFov * aspect, ndc.y * tanHalfFov, -1.0) * d;
  }
  vec3 toSrgb(vec3 c) {  // (the targets hold linear light; the canvas takes sRGB)
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
  }
  // The sky the liquid reflects: dark at the horizon, lighter above (the studio's background hue).
  vec3 sky(vec3 dir) {
    return mix(vec3(0.05, 0.06, 0.08), vec3(0.55, 0.65, 0.8), clamp(dir.y * 0.8 + 0.3, 0.0, 1.0));
  }
  void main() {
    vec3 behind = texture(sceneColour, vUv).rgb;
    float d = texture(depth, vUv).r;
    if (d <= 0.0) { outColor = vec4(toSrgb(behind), 1.0); return; }
    vec3 p = viewPosition(vUv, d);
    // The normal from the smoothed depth: on each axis the one-sided difference with the smaller
    // step in depth (the other may cross a silhouette), or the only neighbour with liquid.
    float dl = texture(depth, vUv - vec2(texel.x, 0.0)).r, dr = texture(depth, vUv + vec2(texel.x, 0.0)).r;
    float db = texture(depth, vUv - vec2(0.0, texel.y)).r, dt = texture(depth, vUv + vec2(0.0, texel.y)).r;
    vec3 ddx = viewPosition(vUv + vec2(texel.x, 0.0), dr) - p, ddx2 = p - viewPosition(vUv - vec2(texel.x, 0.0), dl);
    if (dr <= 0.0 || (dl > 0.0 && abs(ddx2.z) < abs(ddx.z))) ddx = ddx2;
    vec3 ddy = viewPosition(vUv + vec2(0.0, texel.y), dt) - p, ddy2 = p - viewPosition(vUv - vec2(0.0, texel.y), db);
    if (dt <= 0.0 || (db > 0.0 && abs(ddy2.z) < abs(ddy.z))) ddy = ddy2;
    vec3 n = normalize(cross(ddx, ddy));
    vec3 v = normalize(-p);
    if (dot(n, v) < 0.0) n = -n;
    float t = texture(thickness, vUv).r;
    // Schlick's Fresnel for water (F0 = 0.02).
    float fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    vec3 r = viewToWorld * reflect(-v, n);  // in world space, as the cube map was rendered
    vec3 reflected = sky(r);
    if (useEnvironment == 1) {
      // The room's light panels are bright (tens in linear light): compressed (Reinhard) so that a
      // grazing reflection of one is a highlight, not a white speck at every ripple.
      vec3 e = 0.6 * texture(environment, r).rgb;
      reflected = e / (1.0 + e);
    }
    // What is behind, refracted, through t of liquid (Beer-Lambert), and the light the liquid itself
    // scatters back in its colour where that light was taken out.
    vec3 transmitted = exp(-absorption * t);
    vec3 refracted = texture(sceneColour, vUv + n.xy * refraction * t).rgb * transmitted + waterColour * (1.0 - transmitted);
    vec3 h = normalize(lightDir + v);
    float specular = pow(max(dot(n, h), 0.0), 120.0);
    outColor = vec4(toSrgb(mix(refracted, reflected, fresnel) + vec3(specular)), 1.0);
  }`;

function floatTarget(w: number, h: number, type: THREE.TextureDataType, depth: boolean): THREE.WebGLRenderTarget {
  return new THREE.WebGLRenderTarget(w, h, {
    type,
    format: THREE.RGBAFormat,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: depth,
  });
}

export class ScreenSpaceLiquid {
  readonly look: LiquidLook = { filter: 'narrow-range', iterations: 3, filterRadius: 4, absorption: [60, 20, 8], refraction: 0.6, reflection: 'room' };
  passMs: PassTimes = { scene: 0, depth: 0, thickness: 0, smoothing: 0, shading: 0 };

  private readonly impostors = new THREE.InstancedBufferGeometry();
  private readonly impostorScene = new THREE.Scene();
  private readonly impostorMesh: THREE.Mesh;
  private readonly impostorMaterial: THREE.RawShaderMaterial;
  private readonly quadScene = new THREE.Scene();
  private readonly quadCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  private readonly quad: THREE.Mesh;
  private readonly smoothMaterial: THREE.RawShaderMaterial;
  private readonly shadeMaterial: THREE.RawShaderMaterial;
  private sceneTarget: THREE.WebGLRenderTarget;
  private depthTarget: THREE.WebGLRenderTarget;
  private thicknessTarget: THREE.WebGLRenderTarget;
  private pingTarget: THREE.WebGLRenderTarget;
  private pongTarget: THREE.WebGLRenderTarget;
  private smoothed: THREE.WebGLRenderTarget;
  private readonly floatType: THREE.TextureDataType;
  private environment: THREE.WebGLCubeRenderTarget | null = null;

  constructor(private readonly renderer: THREE.WebGLRenderer) {
    const gl = renderer.getContext();
    this.floatType = gl.getExtension('EXT_color_buffer_float') ? THREE.FloatType : THREE.HalfFloatType;
    const square = new THREE.PlaneGeometry(2, 2);
    this.impostors.setAttribute('position', square.getAttribute('position'));
    this.impostors.setIndex(square.getIndex());
    this.impostors.instanceCount = 0;
    this.impostorMaterial = new THREE.RawShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: impostorVertex,
      fragmentShader: impostorFragment,
      uniforms: {
        radius: { value: 0.005 },
        sceneDepth: { value: null },
        resolution: { value: new THREE.Vector2(1, 1) },
        mode: { value: 0 },
      },
    });
    this.impostorMesh = new THREE.Mesh(this.impostors, this.impostorMaterial);
    this.impostorMesh.frustumCulled = false;
    this.impostorScene.add(this.impostorMesh);
    this.smoothMaterial = new THREE.RawShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: quadVertex,
      fragmentShader: smoothFragment,
      uniforms: {
        depth: { value: null },
        sweep: { value: new THREE.Vector2() },
        pixelsPerMetre: { value: 1 },
        radius: { value: 0.005 },
        filterRadius: { value: 3 },
        maxPixels: { value: 24 },
        narrowRange: { value: 1 },
      },
      depthTest: false,
      depthWrite: false,
    });
    this.shadeMaterial = new THREE.RawShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: quadVertex,
      fragmentShader: shadeFragment,
      uniforms: {
        depth: { value: null },
        thickness: { value: null },
        sceneColour: { value: null },
        texel: { value: new THREE.Vector2() },
        tanHalfFov: { value: 1 },
        aspect: { value: 1 },
        refraction: { value: 0.6 },
        absorption: { value: new THREE.Vector3() },
        waterColour: { value: new THREE.Color(0x3a86cc) },
        lightDir: { value: new THREE.Vector3() },
        viewToWorld: { value: new THREE.Matrix3() },
        environment: { value: null },
        useEnvironment: { value: 0 },
      },
      depthTest: false,
      depthWrite: false,
    });
    this.quad = new THREE.Mesh(square, this.smoothMaterial);
    this.quad.frustumCulled = false;
    this.quadScene.add(this.quad);
    this.sceneTarget = this.depthTarget = this.thicknessTarget = this.pingTarget = this.pongTarget = this.smoothed = this.makeTargets(1, 1);
  }

  /** Shares the fluid's position columns (instance attributes; they are replaced after each load). */
  bind(source: THREE.InstancedBufferGeometry): void {
    for (const name of ['position_x', 'position_y', 'position_z']) this.impostors.setAttribute(name, source.getAttribute(name));
  }

  private makeTargets(w: number, h: number): THREE.WebGLRenderTarget {
    this.sceneTarget = new THREE.WebGLRenderTarget(w, h, { type: THREE.HalfFloatType, depthBuffer: true });
    this.sceneTarget.depthTexture = new THREE.DepthTexture(w, h);
    this.depthTarget = floatTarget(w, h, this.floatType, true);
    this.thicknessTarget = floatTarget(w, h, THREE.HalfFloatType, false);
    this.pingTarget = floatTarget(w, h, this.floatType, false);
    this.pongTarget = floatTarget(w, h, this.floatType, false);
    this.smoothed = this.depthTarget;
    return this.sceneTarget;
  }

  private fit(): void {
    const size = this.renderer.getDrawingBufferSize(new THREE.Vector2());
    if (size.x === this.sceneTarget.width && size.y === this.sceneTarget.height) return;
    for (const t of [this.sceneTarget, this.depthTarget, this.thicknessTarget, this.pingTarget, this.pongTarget]) t.dispose();
    this.makeTargets(size.x, size.y);
  }

  /** Draws the scene and over it `count` particles of radius `radius` as a liquid; `measure` times each pass. */
  render(scene: THREE.Scene, camera: THREE.PerspectiveCamera, count: number, radius: number, measure = false): void {
    this.fit();
    const r = this.renderer, gl = r.getContext();
    const w = this.sceneTarget.width, h = this.sceneTarget.height;
    let t0 = performance.now();
    const lap = (key: keyof PassTimes) => {
      if (!measure) return;
      gl.finish();
      const t = performance.now();
      this.passMs[key] = t - t0;
      t0 = t;
    };
    const clear = r.getClearColor(new THREE.Color()), alpha = r.getClearAlpha();
    r.setRenderTarget(this.sceneTarget);
    r.render(scene, camera);
    lap('scene');

    this.impostors.instanceCount = count;
    const u = this.impostorMaterial.uniforms;
    u.sceneDepth.value = this.sceneTarget.depthTexture;
    u.resolution.value.set(w, h);
    r.setClearColor(0x000000, 0);
    // mode 0: the nearest depth; mode 1: the thickness, added up.
    const impostors = (mode: number, splat: number, target: THREE.WebGLRenderTarget) => {
      u.mode.value = mode;
      u.radius.value = splat;
      this.impostorMaterial.blending = mode === 0 ? THREE.NoBlending : THREE.AdditiveBlending;
      this.impostorMaterial.depthTest = this.impostorMaterial.depthWrite = mode === 0;
      r.setRenderTarget(target);
      r.clear();
      r.render(this.impostorScene, camera);
    };
    impostors(0, radius, this.depthTarget);
    lap('depth');
    // Thickness from splats of twice the radius (an eighth of the thickness each: the same volume), so
    // that it varies smoothly instead of particle by particle.
    impostors(1, 2 * radius, this.thicknessTarget);
    lap('thickness');

    // Smoothing: each iteration a horizontal and a vertical sweep, ping-ponging.
    this.quad.material = this.smoothMaterial;
    const s = this.smoothMaterial.uniforms;
    s.pixelsPerMetre.value = h / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2));
    s.radius.value = radius;
    s.filterRadius.value = this.look.filterRadius;
    s.narrowRange.value = this.look.filter === 'narrow-range' ? 1 : 0;
    let source = this.depthTarget;
    const passes = this.look.filter === 'none' ? 0 : this.look.iterations;
    for (let i = 0; i < passes; i++) {
      for (const [dx, dy, target] of [[1 / w, 0, this.pingTarget], [0, 1 / h, this.pongTarget]] as const) {
        s.depth.value = source.texture;
        s.sweep.value.set(dx, dy);
        r.setRenderTarget(target);
        r.render(this.quadScene, this.quadCamera);
        source = target;
      }
    }
    this.smoothed = source;
    lap('smoothing');

    this.quad.material = this.shadeMaterial;
    const c = this.shadeMaterial.uniforms;
    c.depth.value = source.texture;
    c.thickness.value = this.thicknessTarget.texture;
    c.sceneColour.value = this.sceneTarget.texture;
    c.texel.value.set(1 / w, 1 / h);
    c.tanHalfFov.value = Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2);
    c.aspect.value = camera.aspect;
    c.refraction.value = this.look.refraction;
    c.absorption.value.set(...this.look.absorption);
    c.lightDir.value.set(0.4, 0.8, 0.6).normalize().transformDirection(camera.matrixWorldInverse);
    c.viewToWorld.value.setFromMatrix4(camera.matrixWorld);
    c.useEnvironment.value = this.look.reflection === 'room' ? 1 : 0;
    if (this.look.reflection === 'room') c.environment.value = this.environmentMap().texture;
    r.setRenderTarget(null);
    r.setClearColor(clear, alpha);
    r.render(this.quadScene, this.quadCamera);
    lap('shading');
  }

  /** The environment the liquid reflects: three.js's RoomEnvironment (a lit room with light panels)
   *  rendered once into a half-float cube map, 128 texels a face. */
  private environmentMap(): THREE.WebGLCubeRenderTarget {
    if (this.environment) return this.environment;
    this.environment = new THREE.WebGLCubeRenderTarget(128, { type: THREE.HalfFloatType });
    const room = new RoomEnvironment();
    new THREE.CubeCamera(0.1, 100, this.environment).update(this.renderer, room);
    room.traverse((o) => {
      if (o instanceof THREE.Mesh) {
        o.geometry.dispose();
        (o.material as THREE.Material).dispose();
      }
    });
    return this.environment;
  }

  /** The smoothed depth of the last render (0 where there is no liquid), bottom row first, and its size. */
  readDepth(): { width: number; height: number; depth: Float32Array } {
    const t = this.smoothed, n = t.width * t.height, depth = new Float32Array(n);
    if (this.floatType === THREE.FloatType) {
      const buffer = new Float32Array(4 * n);
      this.renderer.readRenderTargetPixels(t, 0, 0, t.width, t.height, buffer);
      for (let i = 0; i < n; i++) depth[i] = buffer[4 * i];
    } else {
      const buffer = new Uint16Array(4 * n);
      this.renderer.readRenderTargetPixels(t, 0, 0, t.width, t.height, buffer);
      for (let i = 0; i < n; i++) depth[i] = THREE.DataUtils.fromHalfFloat(buffer[4 * i]);
    }
    return { width: t.width, height: t.height, depth };
  }
}
