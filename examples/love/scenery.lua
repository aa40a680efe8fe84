-- scenery.lua: what the jelly plays in front of: a sky, a sun, drifting clouds, hills, the
-- floor, the platforms and the gems. Everything is a function of the game's clock, so a scripted
-- run draws the same picture every time.
local Scenery = {}
Scenery.__index = Scenery

local function gradient(x0, y0, x1, y1, top, bottom)
  return love.graphics.newMesh({
    { x0, y0, 0, 0, top[1], top[2], top[3], 1 },
    { x1, y0, 0, 0, top[1], top[2], top[3], 1 },
    { x1, y1, 0, 0, bottom[1], bottom[2], bottom[3], 1 },
    { x0, y1, 0, 0, bottom[1], bottom[2], bottom[3], 1 },
  }, "fan", "static")
end

-- A hill line as a filled strip down to `base`: a sum of two sines.
local function hills(width, base, height, a, b, phase, colour)
  local vertices = {}
  for x = 0, width, 16 do
    local y = base - height * (0.55 + 0.3 * math.sin(x * a + phase) + 0.15 * math.sin(x * b + 2 * phase))
    vertices[#vertices + 1] = { x, y, 0, 0, colour[1], colour[2], colour[3], 1 }
    vertices[#vertices + 1] = { x, base, 0, 0, colour[1], colour[2], colour[3], 1 }
  end
  return love.graphics.newMesh(vertices, "strip", "static")
end

function Scenery.new(game_class)
  local self = setmetatable({ G = game_class }, Scenery)
  local w, h, floor = game_class.WIDTH, game_class.HEIGHT, game_class.FLOOR
  self.sky = gradient(0, 0, w, floor, { 0.32, 0.55, 0.86 }, { 0.98, 0.84, 0.72 })
  self.ground = gradient(0, floor, w, h, { 0.42, 0.30, 0.46 }, { 0.20, 0.13, 0.25 })
  self.far_hills = hills(w, floor, 150, 0.006, 0.017, 0.4, { 0.62, 0.70, 0.86 })
  self.near_hills = hills(w, floor, 90, 0.009, 0.023, 2.1, { 0.45, 0.66, 0.62 })
  return self
end

local function cloud(x, y, s)
  local g = love.graphics
  g.ellipse("fill", x, y, 46 * s, 20 * s)
  g.circle("fill", x - 22 * s, y - 8 * s, 20 * s)
  g.circle("fill", x + 12 * s, y - 16 * s, 26 * s)
end

-- The far scenery (sky to floor), at game time `t` seconds.
function Scenery:draw_back(t)
  local g = love.graphics
  local w = self.G.WIDTH
  g.setColor(1, 1, 1, 1)
  g.draw(self.sky)
  for k = 4, 1, -1 do  -- a soft glow: fainter rings outward
    g.setColor(1, 0.95, 0.8, 0.12)
    g.circle("fill", 800, 140, 46 + 16 * k)
  end
  g.setColor(1, 0.97, 0.84, 1)
  g.circle("fill", 800, 140, 46)
  g.setColor(1, 1, 1, 0.85)
  for _, c in ipairs({ { 120, 140, 1.0, 9 }, { 430, 125, 0.8, 6 }, { 640, 185, 0.65, 12 } }) do
    local x = (c[1] + c[4] * t) % (w + 200) - 100
    cloud(x, c[2], c[3])
  end
  g.setColor(1, 1, 1, 1)
  g.draw(self.far_hills)
  g.draw(self.near_hills)
end

-- The floor and the platforms (with their shadows), in front of the hills.
function Scenery:draw_ground()
  local g = love.graphics
  local G = self.G
  g.setColor(1, 1, 1, 1)
  g.draw(self.ground)
  g.setColor(0.62, 0.47, 0.62, 1)
  g.rectangle("fill", 0, G.FLOOR, G.WIDTH, 6)
  for _, p in ipairs(G.PLATFORMS) do
    g.setColor(0, 0, 0, 0.12)
    g.ellipse("fill", 0.5 * (p[1] + p[2]), G.FLOOR + 4, 0.5 * (p[2] - p[1]) * 0.9, 7)
    g.setColor(0.30, 0.20, 0.35, 1)
    g.rectangle("fill", p[1], p[3], p[2] - p[1], 22, 8, 8)
    g.setColor(0.62, 0.47, 0.62, 1)
    g.rectangle("fill", p[1], p[3], p[2] - p[1], 7, 4, 4)
  end
end

-- The gems not yet taken: bobbing diamonds.
function Scenery:draw_gems(gems, t)
  local g = love.graphics
  for i, gem in ipairs(gems) do
    if not gem.taken then
      local y = gem.y + 5 * math.sin(2.4 * t + i)
      g.setColor(1, 0.86, 0.3, 0.3)
      g.circle("fill", gem.x, y, 17)
      g.setColor(1, 0.78, 0.2, 1)
      g.polygon("fill", gem.x, y - 13, gem.x + 9, y, gem.x, y + 13, gem.x - 9, y)
      g.setColor(1, 0.97, 0.8, 1)
      g.polygon("fill", gem.x, y - 13, gem.x + 3, y - 2, gem.x - 5, y - 1)
    end
  end
end

-- The jelly's shadow on the surface under it: smaller and fainter the higher the jelly is, as
-- wide as the deformed body when it touches.
function Scenery:draw_shadow(centre_x, body_width, height, surface)
  local g = love.graphics
  local k = math.min(math.max(height / 260, 0), 1)
  g.setColor(0.08, 0.02, 0.12, 0.30 * (1 - 0.6 * k))
  g.ellipse("fill", centre_x, surface + 3, 0.5 * body_width * (1 - 0.45 * k), 9 * (1 - 0.4 * k))
end

return Scenery
