<library path="lib/libfuzzy_walker_test_nodelets">
  <class name="fuzzy_walker/ZeroCopyProbe" type="fuzzy_walker::ZeroCopyProbe" base_class_type="nodelet::Nodelet">
    <description>Test only: checks zero-copy hand-over through the keypoint stage.</description>
  </class>
</library>
