-- jelly.lua: the player's jelly, one toonamp object in driven mode, and how it is drawn.
--
-- It is made of strokes around its rest place (rest_x, rest_y): the body (a squircle outline),
-- two eyes, a mouth and a shine. The game moves it (Jelly:place) and steps the world; toonamp
-- deforms every stroke with the same lattice, so the face squashes, stretches and wobbles with
-- the body. Jelly:read copies the deformed strokes and the staging trails out of the world once a
-- frame; Jelly:draw_* draw what was read.
local ffi = require("ffi")

local Jelly = {}
Jelly.__index = Jelly

local BODY_POINTS = 48   -- segments of the outline (closed: one point more)
local EYE_POINTS = 14
local SQUIRCLE = 2.6     -- exponent of the body's outline: 2 is a circle, larger is boxier
local BASE = 0.6         -- below this (in half-sizes from the centre) the lattice is rigid

-- The amplifier a toggle key switches, by number (see main.lua's HUD).
Jelly.TOGGLES = {
  { field = "squash_stretch", label = "squash & stretch" },
  { field = "follow_through", label = "follow-through" },
  { field = "anticipation", label = "anticipation" },
  { field = "staging", label = "trails" },
}

local function closed_ring(cx, cy, rx, ry, n, exponent, width)
  local points = {}
  for i = 0, n do
    local a = 2 * math.pi * i / n
    local c, s = math.cos(a), math.sin(a)
    -- |x/rx|^e + |y/ry|^e = 1, sampled by angle: the signed power of cos and sin.
    local px = rx * (c < 0 and -1 or 1) * math.abs(c) ^ (2 / exponent)
    local py = ry * (s < 0 and -1 or 1) * math.abs(s) ^ (2 / exponent)
    points[#points + 1] = { cx + px, cy + py, width }
  end
  return points
end

local function arc(cx, cy, r, from, to, n, width)
  local points = {}
  for i = 0, n do
    local a = from + (to - from) * i / n
    points[#points + 1] = { cx + r * math.cos(a), cy + r * math.sin(a), width }
  end
  return points
end

-- Strokes of the jelly at rest, centred on (x, y) with half-size r: a list of {points, role}.
local function shape(x, y, r)
  return {
    { role = "body", points = closed_ring(x, y, r, r, BODY_POINTS, SQUIRCLE, 5) },
    { role = "eye", points = closed_ring(x - 0.33 * r, y - 0.14 * r, 0.11 * r, 0.17 * r, EYE_POINTS, 2, 2) },
    { role = "eye", points = closed_ring(x + 0.33 * r, y - 0.14 * r, 0.11 * r, 0.17 * r, EYE_POINTS, 2, 2) },
    { role = "mouth", points = arc(x, y + 0.02 * r, 0.2 * r, 0.25 * math.pi, 0.75 * math.pi, 8, 3) },
    { role = "shine", points = arc(x, y, 0.72 * r, 1.08 * math.pi, 1.36 * math.pi, 8, 6) },
  }
end

-- A jelly of half-size `radius` resting at (x, y) in `world`, with the amplifiers a jumping
-- jelly wants. Raises a Lua error with toonamp's message if the library refuses it. Allocates.
function Jelly.new(toonamp, world, x, y, radius)
  local self = setmetatable({ T = toonamp, C = toonamp.C, world = world, rest_x = x, rest_y = y, radius = radius }, Jelly)
  self.strokes = shape(x, y, radius)
  self:create_object()
  -- Output buffers, reused every frame.
  for _, s in ipairs(self.strokes) do
    s.buffer = ffi.new("toonamp_vec2[?]", #s.points)
    s.count = 0
  end
  self.trail_capacity = toonamp.limits.TOONAMP_MAX_TRAIL_LENGTH or 240
  self.trail_buffer = ffi.new("toonamp_vec2[?]", self.trail_capacity)
  self.trails = {}
  self.size_t = ffi.new("size_t[1]")
  self.width_out = ffi.new("float[1]")
  self.enabled = { true, true, true, true }
  return self
end

-- Makes the jelly's toonamp object from its strokes at rest (driven; squash & stretch,
-- follow-through, anticipation and staging on) and paints its base rigid. Allocates.
function Jelly:create_object()
  local C = self.C
  local strokes = ffi.new("toonamp_stroke[?]", #self.strokes)
  self.stroke_array = strokes
  self.point_arrays = {}  -- the point arrays stay referenced while the library copies them
  for i, s in ipairs(self.strokes) do
    strokes[i - 1], self.point_arrays[i] = self.T.stroke(s.points)
  end
  local desc = C.toonamp_default_object_desc()
  desc.strokes, desc.stroke_count = strokes, #self.strokes
  desc.motion.kind = C.TOONAMP_MOTION_DRIVEN
  local a = desc.amplifiers
  a.squash_stretch.enabled, a.squash_stretch.strength, a.squash_stretch.driven_full_speed = true, 0.25, 1300
  a.follow_through.enabled, a.follow_through.strength = true, 0.5
  a.anticipation.enabled, a.anticipation.distance = true, 0.2
  a.staging.enabled, a.staging.threshold, a.staging.density = true, 340, 6
  a.staging.length, a.staging.width, a.staging.jitter = 48, 9, 0.4
  local id = ffi.new("toonamp_object_id[1]")
  self.T.check(C.toonamp_world_create_object(self.world, desc, id), "create the jelly")
  self.id = ffi.new("toonamp_object_id", id[0])  -- a copy: id[0] is a reference into `id`
  -- The base rides with the game exactly (rigid nodes); the rest is passive and lags. On landing
  -- the base stops dead while the top carries on down: the squash. In flight the top trails.
  local x, y, r = self.rest_x, self.rest_y, self.radius
  local base = ffi.new("toonamp_vec2[4]", { { x - 2 * r, y + BASE * r }, { x + 2 * r, y + BASE * r },
    { x + 2 * r, y + 2 * r }, { x - 2 * r, y + 2 * r } })
  self.T.check(C.toonamp_world_paint_roles(self.world, self.id, base, 4, C.TOONAMP_NODE_RIGID), "paint the base")
  self.place_transform = ffi.new("toonamp_rigid2")
end

-- Puts the jelly back at rest where it was made: a teleport (its wobble and trails go with it,
-- nothing sweeps across the screen), then a reset (no wobble left). No allocation.
function Jelly:reset()
  self.place_transform.angle = 0
  self.place_transform.translation.x, self.place_transform.translation.y = 0, 0
  self.T.check(self.C.toonamp_world_teleport(self.world, self.id, self.place_transform), "teleport the jelly")
  self.T.check(self.C.toonamp_world_reset(self.world, self.id), "reset the jelly")
end

-- The jelly hit the ground at `speed` (px/s, downward): toonamp squashes it against the floor and
-- lets it spring back. No allocation.
function Jelly:impact(speed)
  if speed <= 0 then return end
  self.T.check(self.C.toonamp_world_impact(self.world, self.id, ffi.new("toonamp_vec2", 0, -1), speed), "impact")
end

-- Switches amplifier `k` of Jelly.TOGGLES on or off; returns its new state. Allocates.
function Jelly:toggle(k)
  local settings = ffi.new("toonamp_amplifier_settings")
  self.T.check(self.C.toonamp_world_get_amplifiers(self.world, self.id, settings), "read the amplifiers")
  local field = Jelly.TOGGLES[k].field
  self.enabled[k] = not self.enabled[k]
  settings[field].enabled = self.enabled[k]
  self.T.check(self.C.toonamp_world_set_amplifiers(self.world, self.id, settings), "set the amplifiers")
  return self.enabled[k]
end

-- This frame's place of the jelly's centre (x, y) (before the world steps). No allocation.
function Jelly:place(x, y)
  self.place_transform.angle = 0
  self.place_transform.translation.x = x - self.rest_x
  self.place_transform.translation.y = y - self.rest_y
  self.T.check(self.C.toonamp_world_set_transform(self.world, self.id, self.place_transform), "place the jelly")
end

-- Tells toonamp a move toward (dx, dy) comes in `duration` seconds: the jelly crouches away.
function Jelly:anticipate(dx, dy, duration)
  self.T.check(self.C.toonamp_world_anticipate(self.world, self.id, ffi.new("toonamp_vec2", dx, dy), duration, 0),
    "anticipate")
end

-- Copies the deformed strokes and the trails out of the world (after its step), and measures
-- the body: its box, centre and width/height ratio. O(points + trail points).
function Jelly:read()
  local C, T, n = self.C, self.T, self.size_t
  for k, s in ipairs(self.strokes) do
    T.check(C.toonamp_world_read_stroke(self.world, self.id, k - 1, s.buffer, #s.points, n), "read a stroke")
    s.count = tonumber(n[0])
  end
  local body = self.strokes[1]
  local lx, hx, ly, hy = math.huge, -math.huge, math.huge, -math.huge
  for i = 0, body.count - 1 do
    local p = body.buffer[i]
    lx, hx = math.min(lx, p.x), math.max(hx, p.x)
    ly, hy = math.min(ly, p.y), math.max(hy, p.y)
  end
  self.box = { lx, ly, hx, hy }
  self.centre_x, self.centre_y = 0.5 * (lx + hx), 0.5 * (ly + hy)
  self.ratio = (hx - lx) / (hy - ly)

  T.check(C.toonamp_world_trail_count(self.world, self.id, n), "count the trails")
  local count = tonumber(n[0])
  for t = 1, count do
    T.check(C.toonamp_world_trail_point_count(self.world, self.id, t - 1, n), "size a trail")
    if tonumber(n[0]) > self.trail_capacity then
      self.trail_capacity = tonumber(n[0])
      self.trail_buffer = ffi.new("toonamp_vec2[?]", self.trail_capacity)
    end
    T.check(C.toonamp_world_read_trail(self.world, self.id, t - 1, self.trail_buffer, self.trail_capacity, n,
      self.width_out), "read a trail")
    local trail = self.trails[t] or {}
    trail.count, trail.width = tonumber(n[0]), self.width_out[0]
    for i = 0, trail.count - 1 do
      trail[2 * i + 1], trail[2 * i + 2] = self.trail_buffer[i].x, self.trail_buffer[i].y
    end
    self.trails[t] = trail
  end
  self.trail_count = count
end

-- A stroke's deformed points as a flat Lua list {x1, y1, x2, y2, ...}.
local function flat(s)
  local out = {}
  for i = 0, s.count - 1 do
    out[2 * i + 1], out[2 * i + 2] = s.buffer[i].x, s.buffer[i].y
  end
  return out
end

local function centroid(s)
  local x, y, n = 0, 0, s.count - 1  -- closed: the last point repeats the first
  for i = 0, n - 1 do x, y = x + s.buffer[i].x, y + s.buffer[i].y end
  return x / n, y / n
end

-- A mesh of `n` vertices kept for drawing (made on first use, refilled each frame): no GPU
-- buffer is made per frame.
function Jelly:mesh(key, n, mode)
  self.meshes = self.meshes or {}
  local m = self.meshes[key]
  if not m or m:getVertexCount() < n then
    m = love.graphics.newMesh(n, mode, "stream")
    self.meshes[key] = m
  end
  return m
end

-- The trails: ribbons with their widths, newest end opaque, the old end thin and clear.
function Jelly:draw_trails(colour)
  local g = love.graphics
  g.setColor(1, 1, 1, 1)  -- a mesh's vertex colours are multiplied by the current colour
  for t = 1, self.trail_count do
    local trail = self.trails[t]
    local n = trail.count
    if n >= 2 then
      local vertices = {}
      for i = 0, n - 1 do
        local x, y = trail[2 * i + 1], trail[2 * i + 2]
        local j0, j1 = math.max(i - 1, 0), math.min(i + 1, n - 1)
        local tx, ty = trail[2 * j1 + 1] - trail[2 * j0 + 1], trail[2 * j1 + 2] - trail[2 * j0 + 2]
        local len = math.sqrt(tx * tx + ty * ty)
        if len < 1e-6 then tx, ty, len = 1, 0, 1 end
        local age = i / (n - 1)
        local half = 0.5 * trail.width * (1 - 0.8 * age)
        local nx, ny = -ty / len * half, tx / len * half
        local alpha = colour[4] * (1 - age) ^ 0.8
        vertices[#vertices + 1] = { x + nx, y + ny, 0, 0, colour[1], colour[2], colour[3], alpha }
        vertices[#vertices + 1] = { x - nx, y - ny, 0, 0, colour[1], colour[2], colour[3], alpha }
      end
      local mesh = self:mesh("trail" .. t, 2 * self.trail_capacity, "strip")
      mesh:setVertices(vertices)
      mesh:setDrawRange(1, 2 * n)
      g.draw(mesh)
    end
  end
end

-- The body filled (lighter toward its upper middle, like light through jelly) and outlined, then
-- the face: eyes with a glint, mouth, shine.
function Jelly:draw(palette)
  local g = love.graphics
  local body = self.strokes[1]
  local cx, cy = centroid(body)
  local r = self.radius
  local fx, fy = cx - 0.12 * r, cy - 0.22 * r  -- the fan's centre: where the light comes through
  local top, bottom = self.box[2], self.box[4]
  local light, base, deep = palette.light, palette.body, palette.deep
  local vertices = { { fx, fy, 0, 0, light[1], light[2], light[3], 1 } }
  for i = 0, body.count - 1 do
    local p = body.buffer[i]
    local k = math.min(math.max((p.y - top) / math.max(bottom - top, 1), 0), 1)  -- 0 top .. 1 bottom
    vertices[#vertices + 1] = { p.x, p.y, 0, 0, base[1] + (deep[1] - base[1]) * k, base[2] + (deep[2] - base[2]) * k,
      base[3] + (deep[3] - base[3]) * k, 1 }
  end
  local mesh = self:mesh("body", #vertices, "fan")
  mesh:setVertices(vertices)
  mesh:setDrawRange(1, #vertices)
  g.setColor(1, 1, 1, 1)
  g.draw(mesh)

  g.setLineJoin("bevel")
  g.setColor(palette.outline)
  g.setLineWidth(body.points[1][3])
  g.line(flat(body))

  local shine = self.strokes[5]
  g.setColor(1, 1, 1, 0.55)
  g.setLineWidth(shine.points[1][3])
  g.line(flat(shine))

  for k = 2, 3 do
    local eye = self.strokes[k]
    g.setColor(palette.outline)
    g.polygon("fill", flat(eye))
    local ex, ey = centroid(eye)
    g.setColor(1, 1, 1, 0.95)
    g.circle("fill", ex + 0.03 * r, ey - 0.06 * r, 0.045 * r)
  end
  local mouth = self.strokes[4]
  g.setColor(palette.outline)
  g.setLineWidth(mouth.points[1][3])
  g.line(flat(mouth))
end

return Jelly
