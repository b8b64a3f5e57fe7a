# A split nested in the train side of config/composite.yaml, for choosing the detector's training
# options without looking at the real unseen split: "train" here is the fitting side, "unseen"
# the validation side; the real unseen photos and backgrounds are in neither.
# (config/composite.yaml's header:) the split of the real material into train and unseen (issue #15).
# The one source of truth: rgbd-composite reads it, the trainer should read it, the README and
# the tests quote it. What is unseen must not be used in training, calibration or model selection.
# Paths are relative to data_dir; data_dir is relative to the project root (the parent of this
# file's folder); `rgbd-composite --data-dir DIR` overrides it.
data_dir: ../shared/data

backpacks:
  instances: backpacks/instances.csv
  # Split by photo: both instances of a photo go together. The other 10 photos are train.
  # validation: 3 train photos (4 instances) the fitting side does not see
  unseen_photos:
    - cocomini_000000192699
    - cocotiny_000000565248
    - cocomini_000000107438
  # the real unseen photos of config/composite.yaml: used by neither side here
  excluded_photos:
    - cocomini_000000215657
    - cocotiny_000000262146
    - coco128_000000000257
    - cocomini_000000434204
    - coco128_000000007511

tiny:
  # backpacks-32px/images/n02769748_<n>.JPEG is unseen when n % unseen_modulus == 0, else train.
  boxes: backpacks-32px/boxes.csv
  unseen_modulus: 5

# A background is a path (.pcd: an organized cloud; a folder: its *_rgb/*_depth pairs) or
# {path: "COLOR,DEPTH", name, depth_units_per_metre} for an image pair (.ppm,.pgm: the NYU raw frame).
backgrounds:
  train:
    - mosd-learn/learn1.pcd
    - mosd-learn/learn2.pcd
    - mosd-learn/learn4.pcd
    - mosd-learn/learn5.pcd
    - mosd-learn/learn7.pcd
    - mosd-learn/learn9.pcd
    - mosd-learn/learn11.pcd
    - mosd-learn/learn13.pcd
    - mosd-learn/learn14.pcd
    - mosd-learn/learn15.pcd
    - mosd-learn/learn16.pcd
    - mosd-learn/learn17.pcd
    - mosd-learn/learn18.pcd
    - mosd-learn/learn19.pcd
    - mosd-learn/learn20.pcd
    - mosd-learn/learn21.pcd
    - mosd-learn/learn22.pcd
    - mosd-learn/learn23.pcd
    - mosd-learn/learn24.pcd
    - mosd-learn/learn27.pcd
    - mosd-learn/learn29.pcd
    - pcl/milk_cartoon_all_small_clorox.pcd
    - {path: pcl/grabber_sequences/tiff, name: grabber_tiff}   # 3 consecutive frames, kept together
  unseen:
    - mosd/test0.pcd
    - mosd/test5.pcd
    - mosd/test10.pcd
    - mosd/test16.pcd
    - mosd/test20.pcd
    - mosd/test24.pcd
    - mosd/test28.pcd
    - mosd/test31.pcd
    - pcl/office1.pcd
    - {path: "nyu/NYU_color.ppm,nyu/NYU_depth.pgm", name: nyu}
