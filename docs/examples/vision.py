# docs/examples/vision.py
from cogbaxter import vision

camera = vision.CameraModel.baxter_hand(640, 400)        # or 320x200, 1280x800, ...
builder = vision.SceneBuilder()                          # or wrap a snapshot's arrays:
builder.add_table(vision.pose_xyz_yaw((0.75, 0, -0.19)), (0.8, 1.2, 0.07))
builder.add_block("A", vision.pose_xyz_yaw((0.75, 0, -0.13), 0.3))
scene = builder.build()                                  # vision.BoxScene(pose, size, color, glyphs, kind)
X_WorldCamera = vision.look_at((0.75, 0, 0.25), (0.75, 0, -0.13), up=(1, 0, 0))
renderer = vision.Renderer(camera, color=False)
frame = renderer.render(X_WorldCamera, scene, vision.Lighting(brightness=0.8, noise_sigma=3), seed=17)
for d in vision.Detector(camera, alphabet="ABCLTO").detect(frame):
    d.letter, d.score, d.p_CameraBlock, d.yaw, d.corners, d.X_CameraFace
    print(d.letter, round(d.p_CameraBlock[2], 3))           # A 0.38: 38 cm in front of the lens
