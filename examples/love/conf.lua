-- The window is opened by main.lua once libtoonamp has loaded, so a missing library is reported
-- on the terminal without a window flashing up. No sound: the game has none, and a machine
-- without an audio device (a test under Xvfb) then starts the same.
function love.conf(t)
  t.identity = "toonamp-jelly"
  t.version = "11.4"
  t.window = false
  t.modules.audio = false
  t.modules.sound = false
  t.modules.joystick = false
  t.modules.physics = false
  t.modules.video = false
end
